// ObjectModel: frame (input / principal axes), derived quantities and input checks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "geometry/point_index.hpp"
#include "graspmap/object_model.hpp"
#include "test_util.hpp"

namespace graspmap {
namespace {

using V3 = Eigen::Vector3d;

/// Points on the surface of an axis-aligned box [0,a]x[0,b]x[0,c] on a grid of `step`, with
/// outward normals; plus (when `bump`) a small block on one end so that the shape is skewed
/// along every axis.
Cloud box_cloud(const V3& size, double step, bool bump) {
  Cloud c;
  c.source = "box.ply";
  const int n[3] = {int(std::lround(size.x() / step)), int(std::lround(size.y() / step)),
                    int(std::lround(size.z() / step))};
  for (int i = 0; i <= n[0]; ++i)
    for (int j = 0; j <= n[1]; ++j)
      for (int k = 0; k <= n[2]; ++k) {
        const int idx[3] = {i, j, k};
        V3 normal = V3::Zero();
        for (int a = 0; a < 3; ++a) {
          if (idx[a] == 0) normal[a] = -1;
          if (idx[a] == n[a]) normal[a] = 1;
        }
        if (normal.isZero()) continue;  // interior
        c.points.push_back(V3(i, j, k) * step);
        c.normals.push_back(normal.normalized());
      }
  if (bump)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 4; ++j) {
        c.points.push_back(V3(size.x() - 0.01 + i * 0.002, j * 0.002, size.z() + 0.004));
        c.normals.push_back(V3::UnitZ());
      }
  return c;
}

Cloud transformed(const Cloud& c, const Eigen::Isometry3d& T) {
  Cloud out = c;
  for (auto& p : out.points) p = T * p;
  for (auto& n : out.normals) n = T.linear() * n;
  if (out.viewpoint) out.viewpoint = T * *out.viewpoint;
  return out;
}

TEST(ObjectModel, InputFrameCentroidRadiusSpacingBounds) {
  Cloud c = box_cloud(V3(0.2, 0.06, 0.04), 0.005, false);
  c.viewpoint = V3(1, 2, 3);
  const ObjectModel m(c);
  ASSERT_EQ(m.size(), c.points.size());
  EXPECT_TRUE(m.input_from_object().linear().isIdentity(1e-12));
  const V3 centroid = m.input_from_object().translation();
  EXPECT_NEAR(centroid.x(), 0.1, 1e-9);  // the box is symmetric: centroid at its centre
  EXPECT_NEAR(centroid.y(), 0.03, 1e-9);
  EXPECT_NEAR(centroid.z(), 0.02, 1e-9);
  V3 mean = V3::Zero();
  double radius = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    mean += m.points()[i];
    radius = std::max(radius, m.points()[i].norm());
    EXPECT_LT((m.input_from_object() * m.points()[i] - c.points[i]).norm(), 1e-12);
    EXPECT_LT((m.normals()[i] - c.normals[i]).norm(), 1e-12);
  }
  EXPECT_LT((mean / double(m.size())).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(m.radius(), radius);
  EXPECT_NEAR(m.radius(), V3(0.1, 0.03, 0.02).norm(), 1e-9);
  EXPECT_NEAR(m.spacing(), 0.005, 1e-9);  // grid step
  EXPECT_LT((m.bounds().min() - V3(-0.1, -0.03, -0.02)).norm(), 1e-9);
  EXPECT_LT((m.bounds().max() - V3(0.1, 0.03, 0.02)).norm(), 1e-9);
  ASSERT_TRUE(m.viewpoint().has_value());
  EXPECT_LT((*m.viewpoint() - (V3(1, 2, 3) - centroid)).norm(), 1e-12);
  std::vector<int> ids;
  std::vector<double> d2;
  m.nearest(m.points()[7], 1, ids, d2);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0], 7);  // the index is over the object-frame points
}

TEST(ObjectModel, PcaFrameAlongLongAxisRightHandedAndDeterministic) {
  const Cloud box = box_cloud(V3(0.2, 0.06, 0.04), 0.005, true);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.7, V3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.1, V3::UnitX()))
                   .toRotationMatrix();
  T.translation() = V3(0.5, -0.3, 1.2);
  Cloud input = transformed(box, T);
  input.viewpoint = V3(0, 0, 0);
  ObjectParams params;
  params.frame = FrameMode::PCA;
  const ObjectModel m(input, params);
  const Eigen::Matrix3d R = m.input_from_object().linear();
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-9));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
  // Object x along the box's long axis (input-frame direction T * x), y along the middle one.
  EXPECT_GT(std::fabs(R.col(0).dot(T.linear() * V3::UnitX())), 0.99);
  EXPECT_GT(std::fabs(R.col(1).dot(T.linear() * V3::UnitY())), 0.99);
  const V3 extent = m.bounds().sizes();
  EXPECT_GT(extent.x(), extent.y());
  EXPECT_GT(extent.y(), extent.z());
  for (std::size_t i = 0; i < m.size(); ++i) {
    ASSERT_LT((m.input_from_object() * m.points()[i] - input.points[i]).norm(), 1e-12);
    ASSERT_LT((m.input_from_object().linear() * m.normals()[i] - input.normals[i]).norm(), 1e-12);
  }
  ASSERT_TRUE(m.viewpoint().has_value());
  EXPECT_LT((m.input_from_object() * *m.viewpoint()).norm(), 1e-12);

  // The same object in another pose gets the same object-frame coordinates (sign rule).
  Eigen::Isometry3d U = Eigen::Isometry3d::Identity();
  U.linear() = Eigen::AngleAxisd(M_PI, V3::UnitZ()).toRotationMatrix();  // flips x and y
  U.translation() = V3(-2, 0.1, 0);
  const ObjectModel m2(transformed(box, U), params);
  const ObjectModel m3(box, params);
  for (std::size_t i = 0; i < m.size(); ++i) {
    ASSERT_LT((m2.points()[i] - m.points()[i]).norm(), 1e-9) << i;
    ASSERT_LT((m3.points()[i] - m.points()[i]).norm(), 1e-9) << i;
  }
}

TEST(ObjectModel, ErrorsOnTooFewPointsOrMissingNormals) {
  Cloud small = box_cloud(V3(0.01, 0.01, 0.01), 0.005, false);  // 26 points
  EXPECT_GRASPMAP_ERROR(ObjectModel(small), "box.ply: ", "found 26", "need at least 50");
  ObjectParams few;
  few.min_points = 10;
  EXPECT_NO_THROW(ObjectModel(small, few));
  Cloud no_normals = box_cloud(V3(0.1, 0.1, 0.1), 0.01, false);
  no_normals.normals.clear();
  EXPECT_GRASPMAP_ERROR(ObjectModel(no_normals), "box.ply: ", "no normals");
  Cloud wrong = box_cloud(V3(0.1, 0.1, 0.1), 0.01, false);
  wrong.normals.pop_back();
  const std::string got = "has " + std::to_string(wrong.points.size() - 1) + " normals for " +
                          std::to_string(wrong.points.size()) + " points";
  EXPECT_GRASPMAP_ERROR(ObjectModel(wrong), "box.ply: ", got.c_str());
  Cloud zero = box_cloud(V3(0.1, 0.1, 0.1), 0.01, false);
  zero.normals[3] = V3::Zero();
  EXPECT_GRASPMAP_ERROR(ObjectModel(zero), "box.ply: ", "normal 3");
}

TEST(ObjectModel, MovesKeepTheIndexValid) {
  ObjectModel a(box_cloud(V3(0.1, 0.05, 0.05), 0.005, false));
  const std::size_t n = a.size();
  ObjectModel b(std::move(a));
  EXPECT_EQ(b.size(), n);
  std::vector<int> ids;
  std::vector<double> d2;
  b.nearest(b.points()[3], 1, ids, d2);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0], 3);
}

}  // namespace
}  // namespace graspmap

// Maps a box-shaped cloud with a gripper given in YAML, writes the map, reads it back and prints
// the best cell: the library as a planner would embed it, through the installed headers.
#include <graspmap/cloud.hpp>
#include <graspmap/gripper_io.hpp>
#include <graspmap/map_builder.hpp>
#include <graspmap/map_io.hpp>
#include <graspmap/preprocess.hpp>
#include <graspmap/queries.hpp>
#include <graspmap/version.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer GRIPPER.yaml OUT.h5\n");
    return 2;
  }
  try {
    graspmap::Cloud cloud;  // a 4 x 4 x 8 cm box, points every 4 mm
    cloud.source = "box";
    const double h[3] = {0.02, 0.02, 0.04};
    for (int axis = 0; axis < 3; ++axis)
      for (int side = -1; side <= 1; side += 2)
        for (double a = -1; a <= 1.001; a += 0.1)
          for (double b = -1; b <= 1.001; b += 0.1) {
            Eigen::Vector3d p, n = Eigen::Vector3d::Zero();
            p[axis] = side * h[axis];
            p[(axis + 1) % 3] = a * h[(axis + 1) % 3];
            p[(axis + 2) % 3] = b * h[(axis + 2) % 3];
            n[axis] = side;
            cloud.points.push_back(p);
            cloud.normals.push_back(n);
          }
    const graspmap::ObjectModel object = graspmap::prepare_object(cloud, {});
    const graspmap::GripperModel gripper = graspmap::load_gripper(argv[1]);
    graspmap::MapParams params;
    params.resolution = 0.01;
    const graspmap::GraspMap map = graspmap::build_map(object, gripper, params);
    graspmap::write_map(map, argv[2]);
    const graspmap::GraspMap back = graspmap::read_map(argv[2]);
    const auto best = graspmap::best_cells(back, 1);
    if (best.empty()) {
      std::fprintf(stderr, "consumer: no graspable cell\n");
      return 1;
    }
    std::printf("graspmap %s: %zu graspable cells, best grade %.3f\n", graspmap::version(), back.cells.size(),
                best[0]->measures[graspmap::kGrade]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}

// `graspmap quality` report (apps/quality_report.cpp): parsing, defaults, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "graspmap/error.hpp"
#include "graspmap/wrench.hpp"
#include "quality_report.hpp"

using graspmap::cli::quality_report_json;
using nlohmann::json;

namespace {

const char* kThree = R"({"contacts":[
  {"position":[1,0,0],"normal":[-2,0,0]},
  {"position":[-0.5,0.8660254037844386,0],"normal":[0.5,-0.8660254037844386,0]},
  {"position":[-0.5,-0.8660254037844386,0],"normal":[0.5,0.8660254037844386,0]}]})";

std::string quality_error_of(const std::string& text) {
  try {
    quality_report_json(text, "contacts.json");
  } catch (const graspmap::Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(QualityReport, ThreeContactsWithDefaults) {
  const json r = json::parse(quality_report_json(kThree, "contacts.json"));
  EXPECT_EQ(r["contact_count"], 3);
  EXPECT_TRUE(r["force_closure"].is_boolean());
  EXPECT_EQ(r["force_closure"], true);
  // center = centroid of the positions = 0, torque_scale = max distance = 1; the normal
  // (-2,0,0) is normalised: the values of the unit-normal case (wrench_reference.py).
  EXPECT_NEAR(r["epsilon_l1"].get<double>(), 0.275925155686099, 1e-9);
  EXPECT_NEAR(r["epsilon_linf"].get<double>(), 0.6708203932499367, 1e-9);
  EXPECT_NEAR(r["gws_volume_l1"].get<double>(), 0.07887983515728351, 1e-9);
  EXPECT_NEAR(r["min_singular_value"].get<double>(), std::sqrt(1.5), 1e-12);
  EXPECT_NEAR(r["isotropy"].get<double>(), std::sqrt(0.5), 1e-12);
  const json& p = r["parameters"];
  EXPECT_EQ(p["friction"], 0.5);
  EXPECT_EQ(p["cone_edges"], 8);
  EXPECT_NEAR(p["torque_scale"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(p["center_default"], true);
  EXPECT_EQ(p["torque_scale_default"], true);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p["center"][k].get<double>(), 0.0, 1e-15);
}

TEST(QualityReport, ExplicitParametersAreUsedAndReported) {
  json doc = json::parse(kThree);
  doc["friction"] = 0.8;
  doc["cone_edges"] = 6;
  doc["center"] = {0, 0, 0.5};
  doc["torque_scale"] = 2.0;
  const json r = json::parse(quality_report_json(doc.dump(), "c.json"));
  EXPECT_EQ(r["parameters"]["friction"], 0.8);
  EXPECT_EQ(r["parameters"]["cone_edges"], 6);
  EXPECT_EQ(r["parameters"]["center"][2], 0.5);
  EXPECT_EQ(r["parameters"]["torque_scale"], 2.0);
  EXPECT_EQ(r["parameters"]["center_default"], false);
  EXPECT_NE(r["epsilon_l1"].get<double>(), 0.275925155686099);
}

TEST(QualityReport, SingleContactAndCoincidentContacts) {
  const json r =
      json::parse(quality_report_json(R"({"contacts":[{"position":[1,2,3],"normal":[0,0,1]}]})", "c"));
  EXPECT_EQ(r["force_closure"], false);
  EXPECT_EQ(r["epsilon_l1"], 0.0);
  EXPECT_EQ(r["parameters"]["torque_scale"], 1.0);  // zero spread -> 1
  EXPECT_EQ(r["parameters"]["center"][1], 2.0);
}

TEST(QualityReport, ErrorsNameTheSourceAndTheField) {
  EXPECT_EQ(quality_error_of(
                R"({"contacts":[{"position":[0,0,0],"normal":[1,0,0]},{"position":[1,0,0],"normal":[0,0,1]},
    {"position":[0,1,0],"normal":[0,0,0]}]})"),
            "contacts.json: contacts[2].normal: must be a non-zero finite 3-vector");
  EXPECT_NE(quality_error_of(R"({"contacts":[]})").find("contacts.json: contacts:"), std::string::npos);
  EXPECT_NE(quality_error_of(R"({"friction":0.5})").find("contacts.json: contacts:"), std::string::npos);
  EXPECT_NE(quality_error_of(R"({"contacts":{}})").find("contacts.json: contacts:"), std::string::npos);
  EXPECT_NE(quality_error_of(R"({"contacts":[{"position":[0,"a",0],"normal":[1,0,0]}]})")
                .find("contacts[0].position"),
            std::string::npos);
  EXPECT_NE(
      quality_error_of(R"({"contacts":[{"position":[0,0],"normal":[1,0,0]}]})").find("contacts[0].position"),
      std::string::npos);
  EXPECT_NE(quality_error_of(R"({"contacts":[{"position":[0,0,0]}]})").find("contacts[0].normal"),
            std::string::npos);
  // Absurd lever arms (their torque scale overflowed to a null in the report).
  EXPECT_EQ(quality_error_of(R"({"contacts":[{"position":[1e308,0,0],"normal":[1,0,0]},
    {"position":[-1e308,0,0],"normal":[1,0,0]}]})"),
            "contacts.json: contacts[0].position: must lie within 1e6 m of the origin (is it in metres?)");
  EXPECT_NE(quality_error_of(R"({"contacts":[{"position":[0,0,0],"normal":[1,0,0],"force":1}]})")
                .find("contacts[0].force"),
            std::string::npos);
  const std::string one = R"("contacts":[{"position":[0,0,0],"normal":[1,0,0]}])";
  EXPECT_NE(quality_error_of("{" + one + R"(,"friction":-0.1})").find("contacts.json: friction:"),
            std::string::npos);
  EXPECT_NE(quality_error_of("{" + one + R"(,"friction":"high"})").find("contacts.json: friction:"),
            std::string::npos);
  EXPECT_NE(quality_error_of("{" + one + R"(,"cone_edges":2})").find("contacts.json: cone_edges:"),
            std::string::npos);
  EXPECT_NE(quality_error_of("{" + one + R"(,"cone_edges":4.5})").find("contacts.json: cone_edges:"),
            std::string::npos);
  EXPECT_NE(quality_error_of("{" + one + R"(,"center":[0,0]})").find("contacts.json: center:"),
            std::string::npos);
  EXPECT_NE(quality_error_of("{" + one + R"(,"torque_scale":0})").find("contacts.json: torque_scale:"),
            std::string::npos);
  EXPECT_NE(quality_error_of("{" + one + R"(,"frcition":0.3})").find("contacts.json: frcition:"),
            std::string::npos);
  EXPECT_NE(quality_error_of("{" + one).find("contacts.json: invalid JSON"), std::string::npos);
  EXPECT_NE(quality_error_of("[1,2]").find("contacts.json:"), std::string::npos);
  // An integral float is accepted as cone_edges.
  EXPECT_EQ(
      json::parse(quality_report_json("{" + one + R"(,"cone_edges":5.0})", "c"))["parameters"]["cone_edges"],
      5);
}

TEST(QualityReport, FingersGroupContactsForLinfOnly) {
  // Two pads of four contacts on opposite faces of a box, grouped as two fingers: the report is
  // wrench_measures with those fingers (each contact its own finger would take seconds here).
  json doc;
  std::vector<graspmap::Contact> contacts;
  std::vector<int> finger;
  for (int s : {-1, 1})
    for (int i = 0; i < 4; ++i) {
      graspmap::Contact c;
      c.position = Eigen::Vector3d(0.03 * s, i & 1 ? 0.01 : -0.01, i & 2 ? 0.01 : -0.01);
      c.normal = Eigen::Vector3d(-s, 0, 0);
      contacts.push_back(c);
      finger.push_back(s < 0 ? 0 : 7);
      doc["contacts"].push_back({{"position", {c.position.x(), c.position.y(), c.position.z()}},
                                 {"normal", {c.normal.x(), c.normal.y(), c.normal.z()}},
                                 {"finger", finger.back()}});
    }
  const json r = json::parse(quality_report_json(doc.dump(), "pads.json"));
  EXPECT_EQ(r["parameters"]["fingers"], 2);
  graspmap::WrenchParams p;
  p.center = Eigen::Vector3d::Zero();
  p.torque_scale = r["parameters"]["torque_scale"].get<double>();
  const graspmap::WrenchMeasures w = graspmap::wrench_measures(contacts, finger, p);
  ASSERT_TRUE(w.force_closure);
  ASSERT_TRUE(std::isfinite(w.epsilon_linf));
  EXPECT_EQ(r["epsilon_linf"].get<double>(), w.epsilon_linf);
  EXPECT_EQ(r["epsilon_l1"].get<double>(), w.epsilon_l1);
  EXPECT_EQ(r["gws_volume_l1"].get<double>(), w.gws_volume_l1);
  // Three contacts, the last two one finger: one unit of force less than three fingers, so
  // epsilon_linf shrinks; epsilon_l1 stays.
  json three = json::parse(kThree);
  for (int i = 0; i < 3; ++i) three["contacts"][std::size_t(i)]["finger"] = i == 0 ? 0 : 1;
  const json grouped = json::parse(quality_report_json(three.dump(), "c.json"));
  const json alone = json::parse(quality_report_json(kThree, "c.json"));
  EXPECT_EQ(grouped["parameters"]["fingers"], 2);
  EXPECT_EQ(alone["parameters"]["fingers"], 3);
  EXPECT_LT(grouped["epsilon_linf"].get<double>(), alone["epsilon_linf"].get<double>());
  EXPECT_EQ(grouped["epsilon_l1"], alone["epsilon_l1"]);
}

TEST(QualityReport, FingerErrorsNameTheContact) {
  const std::string a = R"({"position":[0,0,0],"normal":[1,0,0])";
  const std::string b = R"({"position":[1,0,0],"normal":[-1,0,0])";
  EXPECT_EQ(quality_error_of(R"({"contacts":[)" + a + R"(,"finger":0},)" + b + "}]}"),
            "contacts.json: contacts[1].finger: missing (contacts[0] has a finger: every contact needs one)");
  EXPECT_EQ(quality_error_of(R"({"contacts":[)" + a + "}," + b + R"(,"finger":0}]})"),
            "contacts.json: contacts[1].finger: given, but contacts[0] has none (all or none have a finger)");
  EXPECT_NE(quality_error_of(R"({"contacts":[)" + a + R"(,"finger":-1}]})")
                .find("contacts[0].finger: must be an integer"),
            std::string::npos);
  EXPECT_NE(quality_error_of(R"({"contacts":[)" + a + R"(,"finger":1.5}]})")
                .find("contacts[0].finger: must be an integer"),
            std::string::npos);
  EXPECT_EQ(
      quality_error_of(R"({"contacts":[)" + a + R"(,"finger":0},)" + b + R"(,"finger":1},)" + a +
                       R"(,"finger":0}]})"),
      "contacts.json: contacts[2].finger: finger 0 again after another finger (a finger's contacts must be "
      "consecutive)");
}

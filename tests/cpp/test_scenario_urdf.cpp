// A scenario whose chaser is a URDF file, read by the C++ reader that
// postcapture-sim and the C API use: the file's model at the angles the scenario
// names by link, the contact on a massless link where the file's joint origins put
// it, the file recorded, and a URDF joint's name refused for its link's.
#include <gtest/gtest.h>

#include <string>

#include <Eigen/Geometry>

#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "postcapture/io/scenario.hpp"
#include "postcapture/io/urdf.hpp"
#include "test_support.hpp"

using namespace postcapture;

namespace {

const std::string kArm = POSTCAPTURE_TEST_DATA_DIR "/arm.urdf";

std::string scenario(const std::string& angles) {
  return "name = \"urdf-arm\"\n[orbit]\nfree_space = true\n"
         "[chaser.urdf]\nfile = \"" + kArm + "\"\nangles_deg = { " + angles + " }\n"
         "[chaser.contact]\nbody = \"tool\"\noffset = [0.0, 0.2, 0.0]\n"
         "[[payload.bodies]]\nname = \"satellite\"\nmass = 100.0\ninertia = [10.0, 12.0, 14.0]\n"
         "[payload.contact]\nbody = \"satellite\"\noffset = [-0.5, 0.0, 0.0]\n"
         "[payload.initial]\nspin_rate_rpm = 0.0\n"
         "[approach]\n[approach.soft]\nkind = \"matched\"\n[approach.hard]\nkind = \"matched\"\n[impact]\n"
         "[simulation]\nt_end = 1.0\noutput_rate = 10.0\n";
}


}  // namespace

TEST(ScenarioUrdf, ChaserIsTheFileAtTheNamedAnglesWithTheContactOnAFrameLink) {
  const Scenario s = parse_scenario(scenario("upper = 30.0, hand = -20.0"), "urdf.toml");
  const Model arm = load_urdf(kArm).model;
  ASSERT_EQ(s.chaser.bodies.size(), arm.bodies.size());
  ASSERT_EQ(s.files, std::vector<std::string>{kArm});
  const int upper = s.chaser.body_index("upper"), hand = s.chaser.body_index("hand");
  EXPECT_NEAR(s.chaser_q0[s.chaser.bodies[upper].idx_q], 30.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(s.chaser_q0[s.chaser.bodies[hand].idx_q], -20.0 * M_PI / 180.0, 1e-15);
  Data a(s.chaser), b(arm);
  EXPECT_EQ(mass_matrix(s.chaser, a, s.chaser_q0), mass_matrix(arm, b, s.chaser_q0));
  // tests/data/arm.urdf: the shoulder at (0, 0, 0.5), rpy (0.3, -0.2, 0.7), axis (0, 0.6, 0.8);
  // the tool frame at (0.8, 0, 0), rpy (0, 0, pi/2) on the upper arm; then the contact's offset.
  const Mat3 shoulder = test::rpy(0.3, -0.2, 0.7) * Eigen::AngleAxisd(30.0 * M_PI / 180.0, Vec3(0, 0.6, 0.8)).toRotationMatrix();
  const Mat3 tool = shoulder * test::rpy(0, 0, M_PI / 2);
  const Vec3 position = Vec3(0, 0, 0.5) + shoulder * Vec3(0.8, 0, 0) + tool * Vec3(0, 0.2, 0);
  Data d(s.chaser);
  const VecX v = VecX::Zero(s.chaser.nv);
  forward_kinematics(s.chaser, d, s.chaser_q0, v);
  FrameState contact;
  contact.resize(s.chaser.nv);
  frame_kinematics(s.chaser, d, s.chaser_contact, s.chaser_q0, v, contact);
  EXPECT_LT((contact.position - position).norm(), 1e-12) << contact.position.transpose();
  EXPECT_LT((contact.rotation - tool).norm(), 1e-12);
  // The shoulder's <dynamics> are its losses.
  EXPECT_EQ(s.chaser.bodies[upper].losses.damping, 0.7);
}

TEST(ScenarioUrdf, AJointsNameIsRefusedForTheLinkItMoves) {
  try {
    parse_scenario(scenario("shoulder = 30.0"), "urdf.toml");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("chaser.urdf.angles_deg.shoulder = 30.0: expected an angle keyed by the link "
                                         "its joint moves: URDF joint 'shoulder' moves link 'upper'"),
              std::string::npos)
        << e.what();
  }
}

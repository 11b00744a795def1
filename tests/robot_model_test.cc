// The paper's robot: the model file generated from ANYbotics' URDF, and legged_gym's LSTM
// actuator network evaluated natively against LibTorch's own run of the TorchScript file.
#include <gtest/gtest.h>
#include <torch/script.h>

#include <fstream>
#include <random>
#include <sstream>

#include "dppo/config/config_file.h"
#include "dppo/tasks/locomotion/deployment.h"
#include "dppo/tasks/locomotion/lstm_actuator.h"
#include "dppo/tasks/locomotion/robot.h"
#include "dppo/tasks/locomotion/urdf_import.h"
#include "dppo/util/files.h"

namespace dppo {
namespace {

const std::string kAssets = std::string(DPPO_SOURCE_DIR) + "/assets/robots/anymal_c/";

std::string urdf() { return read_regular_file(kAssets + "anymal_c.urdf"); }

LocomotionConfig robot(const std::string& name) {
  LocomotionConfig c;
  c.robot = name;
  return c;
}

// foot centres at legged_gym's default pose, the base at the origin, in LF, RF, LH, RH order
std::vector<std::array<double, 3>> feet_at_default_pose(const mjModel* m) {
  MjDataPtr d(mj_makeData(m));
  d->qpos[0] = d->qpos[1] = d->qpos[2] = 0;  // the base at the origin, upright
  d->qpos[3] = 1;
  const char* legs[] = {"LF", "RF", "LH", "RH"};
  const char* joints[] = {"_HAA", "_HFE", "_KFE"};
  for (int l = 0; l < 4; ++l) {
    for (int k = 0; k < 3; ++k) {
      const int j = mj_name2id(m, mjOBJ_JOINT, (std::string(legs[l]) + joints[k]).c_str());
      EXPECT_GE(j, 0);
      d->qpos[m->jnt_qposadr[j]] = default_joint_angles()[3 * l + k];
    }
  }
  mj_kinematics(m, d.get());
  std::vector<std::array<double, 3>> feet;
  for (int l = 0; l < 4; ++l) {
    // in the URDF's own compile the foot sphere is the only sphere of the leg's shank body
    const int shank = mj_name2id(m, mjOBJ_BODY, (std::string(legs[l]) + "_SHANK").c_str());
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] == shank && m->geom_type[g] == mjGEOM_SPHERE) {
        feet.push_back({d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]});
      }
    }
  }
  return feet;
}

TEST(Robot, ModelFileIsTheUrdfs) {
  // the committed model file is what tools/urdf_to_mjcf writes from the URDF today
  EXPECT_EQ(robot_xml("anymal_c"), mjcf_from_urdf(urdf()))
      << "regenerate: build/urdf_to_mjcf assets/robots/anymal_c/anymal_c.urdf "
         "src/dppo/tasks/locomotion/anymal_c.xml";
}

TEST(Robot, MassAndFeetAtTheDefaultPoseAreTheUrdfs) {
  const MjModelPtr reference = compile_urdf(urdf());
  const MjModelPtr model = build_scene(nullptr, robot("anymal_c"));
  EXPECT_NEAR(mj_getTotalmass(model.get()), mj_getTotalmass(reference.get()), 1e-6);
  EXPECT_NEAR(mj_getTotalmass(model.get()), 52.13485, 1e-6);  // the URDF's links summed
  const auto feet = feet_at_default_pose(model.get()),
             expected = feet_at_default_pose(reference.get());
  ASSERT_EQ(feet.size(), 4u);
  ASSERT_EQ(expected.size(), 4u);
  const double readme[4][3] = {{0.4527, 0.3012, -0.5188},
                               {0.4527, -0.3012, -0.5188},
                               {-0.4527, 0.3012, -0.5188},
                               {-0.4527, -0.3012, -0.5188}};
  for (int f = 0; f < 4; ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(feet[f][k], expected[f][k], 1e-6) << "foot " << f << " axis " << k;
      EXPECT_NEAR(feet[f][k], readme[f][k], 1e-4) << "foot " << f << " axis " << k;
    }
  }
  // every body's mass and principal inertia as MuJoCo compiles the URDF itself
  for (int b = 1; b < reference->nbody; ++b) {
    const char* name = mj_id2name(reference.get(), mjOBJ_BODY, b);
    const int own = mj_name2id(model.get(), mjOBJ_BODY, name);
    ASSERT_GE(own, 0) << name;
    EXPECT_NEAR(model->body_mass[own], reference->body_mass[b], 1e-9) << name;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(model->body_inertia[3 * own + k], reference->body_inertia[3 * b + k], 1e-9);
    }
  }
}

TEST(Robot, JointOrderIsTheExportsOrder) {
  for (const char* name : {"anymal_c", "anymal_c_like"}) {
    const MjModelPtr model = build_scene(nullptr, robot(name));
    const Json deployment = locomotion_deployment(robot(name), false);
    const auto& order = deployment["joint_order"];
    ASSERT_EQ(order.size(), static_cast<size_t>(kNumJoints));
    ASSERT_EQ(model->nu, kNumJoints);
    for (int j = 0; j < kNumJoints; ++j) {
      // joint j + 1 (after the free joint) is driven by actuator j, and both carry the name
      const std::string expected = order[j].get<std::string>();
      EXPECT_EQ(mj_id2name(model.get(), mjOBJ_JOINT, j + 1), expected) << name;
      EXPECT_EQ(model->actuator_trnid[2 * j], j + 1) << name;
      EXPECT_EQ(model->jnt_qposadr[j + 1], 7 + j) << name;
    }
    EXPECT_EQ(deployment["robot"], name);
  }
}

TEST(Robot, ContactClassesAreLeggedGyms) {
  const MjModelPtr model = build_scene(nullptr, robot("anymal_c"));
  const RobotIndex index = index_robot(model.get());
  int feet = 0, base = 0;
  for (int g = 0; g < model->ngeom; ++g) {
    feet += index.kind[g] == GeomKind::kFoot;
    base += index.kind[g] == GeomKind::kBase;
  }
  EXPECT_EQ(feet, 4);
  EXPECT_EQ(base, 1);                     // the base capsule
  EXPECT_EQ(index.penalized.size(), 8u);  // a knee drive (THIGH) and a shank adapter per leg
  for (int g : index.penalized) {
    const std::string body = mj_id2name(model.get(), mjOBJ_BODY, model->geom_bodyid[g]);
    EXPECT_TRUE(body.ends_with("_THIGH") || body.ends_with("_SHANK")) << body;
    EXPECT_EQ(model->geom_type[g], mjGEOM_CAPSULE);  // cylinders as capsules
  }
  // the visual links neither collide nor weigh
  for (int g = 0; g < model->ngeom; ++g) {
    if (index.kind[g] == GeomKind::kOther) EXPECT_EQ(model->geom_conaffinity[g], 0);
  }
}

TEST(Robot, SavedConfigsWithoutTheKeyKeepTheOldRobot) {
  // a config written before locomotion.robot existed trained the model from public facts
  const TrainConfig old = read_saved_config_text("task = \"locomotion_rough\"\n", "old.toml");
  EXPECT_EQ(old.locomotion.robot, "anymal_c_like");
  EXPECT_EQ(TrainConfig{}.locomotion.robot, "anymal_c");
  EXPECT_EQ(TrainConfig{}.locomotion.control.actuator, "lstm");
  const TrainConfig kept = read_saved_config(std::string(DPPO_SOURCE_DIR) +
                                             "/results/locomotion_rough/wang/config.toml");
  EXPECT_EQ(kept.locomotion.robot, "anymal_c_like");
  EXPECT_EQ(kept.locomotion.control.actuator, "pd");
}

// --- the actuator network ---

std::string network_bytes() { return read_regular_file(kAssets + "anydrive_v3_lstm.pt"); }

TEST(LstmActuator, ReadmeCheckValues) {
  // assets/robots/anymal_c/README.md: three joints, the same input five times, zero state
  LstmActuator actuator(anydrive_v3_weights());
  actuator.reset();
  double error[kNumJoints] = {0.1, 0, -0.2}, velocity[kNumJoints] = {0, 1.0, 0}, tau[kNumJoints];
  const double expected[5][3] = {{5.1625, -2.1252, -7.3591},
                                 {7.7673, -5.1420, -14.2390},
                                 {8.8379, -6.5004, -17.3442},
                                 {9.0974, -6.6637, -18.0742},
                                 {9.0571, -6.2559, -17.7970}};
  for (int step = 0; step < 5; ++step) {
    actuator.torques(error, velocity, tau);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(tau[j], expected[step][j], 5e-5) << step << " " << j;
  }
  actuator.reset();  // a reset starts the drive from rest again
  actuator.torques(error, velocity, tau);
  EXPECT_NEAR(tau[0], expected[0][0], 5e-5);
}

// LibTorch's run of the file (in double: the network's value; in float: as legged_gym runs it)
// and the native one on the same 1000 random steps of 12 joints; the largest difference in N m
double worst_difference(torch::Dtype dtype) {
  std::istringstream in(network_bytes());
  torch::jit::Module module = torch::jit::load(in);
  module.eval();
  module.to(dtype);
  torch::NoGradGuard no_grad;
  LstmActuator actuator(anydrive_v3_weights());
  std::mt19937 rng(7);
  std::normal_distribution<double> error(0, 0.3), velocity(0, 4);
  const auto options = torch::TensorOptions().dtype(dtype);
  at::Tensor h = torch::zeros({2, kNumJoints, 8}, options), c = torch::zeros_like(h);
  double worst = 0;
  for (int step = 0; step < 1000; ++step) {
    double e[kNumJoints], v[kNumJoints], tau[kNumJoints];
    at::Tensor x = torch::empty({kNumJoints, 1, 2}, torch::kDouble);
    for (int j = 0; j < kNumJoints; ++j) {
      e[j] = error(rng), v[j] = velocity(rng);
      if (dtype == torch::kFloat) e[j] = static_cast<float>(e[j]), v[j] = static_cast<float>(v[j]);
      x[j][0][0] = e[j], x[j][0][1] = v[j];
    }
    const auto out = module.forward({x.to(dtype), c10::ivalue::Tuple::create({h, c})}).toTuple();
    const at::Tensor reference = out->elements()[0].toTensor().to(torch::kDouble);
    const auto state = out->elements()[1].toTuple();
    h = state->elements()[0].toTensor(), c = state->elements()[1].toTensor();
    actuator.torques(e, v, tau);
    for (int j = 0; j < kNumJoints; ++j) {
      worst = std::max(worst, std::abs(tau[j] - reference[j].item<double>()));
    }
  }
  return worst;
}

TEST(LstmActuator, EqualsLibTorchsRunOfTheFileOverLongSequences) {
  EXPECT_LE(worst_difference(torch::kDouble), 1e-9) << "N m";
  // LibTorch in float rounds: 1.4e-5 N m from the exact value at torques up to 55 N m
  EXPECT_LE(worst_difference(torch::kFloat), 5e-5) << "N m";
}

TEST(LstmActuator, RefusesAFileThatIsNotTheNetwork) {
  EXPECT_THROW(
      {
        try {
          read_lstm_actuator("not a TorchScript file", "bad.pt");
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("bad.pt"), std::string::npos);
          throw;
        }
      },
      std::runtime_error);
  // a module with an LSTM of another size names the parameter that does not fit
  torch::jit::Module lstm("lstm"), net("net");
  lstm.register_parameter("weight_ih_l0", torch::zeros({32, 3}), false);
  net.register_module("lstm", lstm);
  std::ostringstream saved;
  net.save(saved);
  try {
    read_lstm_actuator(saved.str(), "wide.pt");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("wide.pt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lstm.weight_ih_l0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dppo

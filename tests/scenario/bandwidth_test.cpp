// controller.bandwidth = { omega_c, omega_o }: c1 = omega_c and the observer's bandwidth
// omega_o (RESO's and LESO's omega0, USDE's k = 1 / omega_o), the same scenario as the keys
// written out; each conflict an error at its key.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "scenario/error.hpp"
#include "scenario/scenario.hpp"

namespace adrcsm::scenario {
namespace {

std::string text(const std::string& controller) {
  return "name = \"bw\"\n[simulation]\nduration = 0.1\nsample_time = 0.001\n[plant]\n"
         "model = \"paper-nominal\"\n[reference]\nsignal = \"sine\"\n[[controller]]\n"
         "name = \"A\"\nlaw = { type = \"sprl\", epsilon = 20 }\n" +
         controller;
}

ControllerSpec controller(const std::string& keys) {
  return load_text(text(keys), "bw.toml").controllers.at(0);
}

std::string error(const std::string& keys) {
  try {
    load_text(text(keys), "bw.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Bandwidth, SetsC1AndTheObserversBandwidth) {
  const ControllerSpec reso = controller(
      "bandwidth = { omega_c = 12, omega_o = 60 }\nobserver = { type = \"reso\", e3_hat0 = 1 }\n");
  EXPECT_EQ(reso.params.c1, 12.0);
  EXPECT_EQ(std::get<ResoParams<double>>(reso.observer).omega0, 60.0);
  EXPECT_EQ(std::get<ResoParams<double>>(reso.observer).e3_hat0, 1.0);
  const ControllerSpec leso = controller(
      "bandwidth = { omega_c = 12, omega_o = 60 }\nobserver = { type = \"leso\", method = \"zoh\" "
      "}\n");
  EXPECT_EQ(std::get<LesoParams<double>>(leso.observer).omega0, 60.0);
  EXPECT_EQ(std::get<LesoParams<double>>(leso.observer).method, Discretization::kZeroOrderHold);
  const ControllerSpec usde =
      controller("bandwidth = { omega_c = 12, omega_o = 40 }\nobserver = { type = \"usde\" }\n");
  EXPECT_EQ(std::get<UsdeParams<double>>(usde.observer).k, 1.0 / 40.0);
  // omega_c alone: the observer keeps its own keys.
  const ControllerSpec alone =
      controller("bandwidth = { omega_c = 7 }\nobserver = { type = \"reso\", omega0 = 9 }\n");
  EXPECT_EQ(alone.params.c1, 7.0);
  EXPECT_EQ(std::get<ResoParams<double>>(alone.observer).omega0, 9.0);
}

TEST(Bandwidth, EachConflictIsAnErrorAtItsKey) {
  EXPECT_EQ(error("c1 = 3\nbandwidth = { omega_c = 10 }\n"),
            "bw.toml:12: controller[0].c1: give c1 or bandwidth.omega_c, not both (omega_c sets "
            "c1)");
  EXPECT_EQ(error("bandwidth = { omega_c = 10, omega_o = 40 }\n"
                  "observer = { type = \"reso\", omega0 = 5 }\n"),
            "bw.toml:13: controller[0].observer.omega0: given twice: here and as "
            "bandwidth.omega_o");
  EXPECT_EQ(error("bandwidth = { omega_c = 10, omega_o = 40 }\n"
                  "observer = { type = \"usde\", k = 0.1 }\n"),
            "bw.toml:13: controller[0].observer.k: given twice: here and as bandwidth.omega_o "
            "(k = 1 / omega_o)");
  EXPECT_EQ(error("bandwidth = { omega_c = 10, omega_o = 40 }\nobserver = { type = \"model\" }\n"),
            "bw.toml:13: controller[0].observer.type: \"model\" has no bandwidth for "
            "bandwidth.omega_o (reso, leso and usde have)");
  EXPECT_EQ(error("bandwidth = { omega_c = 10, omega_o = 40 }\n"),
            "bw.toml:12: controller[0].bandwidth: omega_o is the observer's bandwidth, and this "
            "controller has no observer");
  EXPECT_EQ(
      error("bandwidth = { omega_c = -1 }\n").find("bw.toml:12: controller[0].bandwidth.omega_c: "),
      0u);
  EXPECT_NE(
      error("bandwidth = { omega_c = 1, omega_0 = 2 }\n").find("allowed here: omega_c, omega_o"),
      std::string::npos);
}

}  // namespace
}  // namespace adrcsm::scenario

#include "process_force.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mpos::cellsim {
namespace {

TEST(ProcessForce, SignedDofsGiveTheirDirections) {
  const PoseVector f = process_force("-X,+Z,+C");
  EXPECT_EQ(f[0], -1.0);
  EXPECT_EQ(f[1], 0.0);
  EXPECT_EQ(f[2], 1.0);
  EXPECT_EQ(f[5], 1.0);
}

TEST(ProcessForce, AnythingElseIsRefusedByName) {
  for (const char* bad : {"X", "-Q", "+X,,+Y", "", "+X,-X", "+x"}) {
    EXPECT_THROW(process_force(bad), std::invalid_argument) << bad;
  }
  try {
    process_force("+X,-X");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("X is given twice"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mpos::cellsim

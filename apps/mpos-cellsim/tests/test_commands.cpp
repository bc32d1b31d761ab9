#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"

namespace mpos::cellsim {
namespace {

const std::vector<std::string> kNames{"s1", "s2", "s3", "s4"};

Command parse(const std::string& line) { return parse_command(line, kNames); }

std::string error_of(const std::string& line) {
  try {
    parse(line);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Commands, ParsesEveryRequest) {
  EXPECT_EQ(parse("status").kind, CommandKind::kStatus);
  EXPECT_EQ(parse("  status \n").kind, CommandKind::kStatus);

  Command c = parse("part 0.5 -0.25 +1 0.1 0 -0.2");
  EXPECT_EQ(c.kind, CommandKind::kPart);
  EXPECT_DOUBLE_EQ(c.part[0], 0.5);
  EXPECT_DOUBLE_EQ(c.part[1], -0.25);
  EXPECT_DOUBLE_EQ(c.part[2], 1.0);
  EXPECT_DOUBLE_EQ(c.part[5], -0.2);

  c = parse("fault s2 nan");
  EXPECT_EQ(c.kind, CommandKind::kFault);
  EXPECT_EQ(c.sensor, 1U);
  EXPECT_EQ(c.fault, sim::SensorFault::kNaN);
  EXPECT_EQ(parse("fault s4 freeze").fault, sim::SensorFault::kFrozen);
  EXPECT_EQ(parse("fault s1 dead").fault, sim::SensorFault::kDead);
  EXPECT_EQ(parse("fault s1 ok").fault, sim::SensorFault::kNone);

  c = parse("net lose 3");
  EXPECT_EQ(c.kind, CommandKind::kNetLose);
  EXPECT_EQ(c.count, 3);
  c = parse("net delay 30 2");
  EXPECT_EQ(c.kind, CommandKind::kNetDelay);
  EXPECT_EQ(c.delay_ms, 30);
  EXPECT_EQ(c.count, 2);

  EXPECT_EQ(parse("home").kind, CommandKind::kHome);
  EXPECT_EQ(parse("teach").kind, CommandKind::kTeach);
  c = parse("program position");
  EXPECT_EQ(c.kind, CommandKind::kProgramPosition);
  EXPECT_DOUBLE_EQ(c.timeout_s, kDefaultProgramTimeoutS);
  EXPECT_DOUBLE_EQ(parse("program position 2.5").timeout_s, 2.5);
  EXPECT_DOUBLE_EQ(parse("wait").timeout_s, kDefaultWaitTimeoutS);
  EXPECT_DOUBLE_EQ(parse("wait 5").timeout_s, 5.0);
  EXPECT_EQ(parse("quit").kind, CommandKind::kQuit);
}

TEST(Commands, ExplainsWhatIsWrong) {
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of("jump").find("unknown request 'jump'"), std::string::npos);
  EXPECT_NE(error_of("part 1 2 3").find("usage: part"), std::string::npos);
  EXPECT_NE(error_of("part 1 2 3 4 5 x").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(error_of("part 1 2 300 0 0 0").find("100 mm"), std::string::npos);
  EXPECT_NE(error_of("part 1 2 3 0 0 nan").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("fault s9 nan").find("unknown sensor 's9' (have s1, s2, s3, s4)"),
            std::string::npos);
  EXPECT_NE(error_of("fault s1 broken").find("dead, freeze, nan, ok"), std::string::npos);
  EXPECT_NE(error_of("net lose 0").find("1..1000000"), std::string::npos);
  EXPECT_NE(error_of("net lose 2.5").find("whole number"), std::string::npos);
  EXPECT_NE(error_of("net delay 10").find("usage: net delay"), std::string::npos);
  EXPECT_NE(error_of("net jitter 1").find("usage: net"), std::string::npos);
  EXPECT_NE(error_of("program home").find("usage: program position"), std::string::npos);
  EXPECT_NE(error_of("program position -1").find("timeout"), std::string::npos);
  EXPECT_NE(error_of("wait 1 2").find("too many"), std::string::npos);
  EXPECT_NE(error_of("status now").find("usage: status"), std::string::npos);
}

TEST(Commands, SplitsOnAnyWhitespace) {
  EXPECT_EQ(split_words(" a\tb  c\r\n"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(split_words(" \t ").empty());
}

}  // namespace
}  // namespace mpos::cellsim

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "mpos/rsi/robot_packet.hpp"
#include "sample_packets.hpp"

namespace mpos::rsi {
namespace {

const TagSet kTags{"Digout.o1", "Digout.o2", "DiL"};

ParseResult parse(std::string_view packet, const TagSet& tags = kTags) {
  RobotPacket p;
  return parse_robot_packet(packet, tags, p);
}

// A minimal good packet with `inside` spliced in before IPOC.
std::string with(std::string_view inside) {
  return "<Rob Type=\"KUKA\">" + std::string(inside) + "<IPOC>1</IPOC></Rob>";
}

// Every prefix shorter than the complete root is truncated; from there on it is ok.
void expect_every_cut_truncated(std::string_view packet) {
  const std::size_t end = samples::root_end(packet, "Rob");
  for (std::size_t n = 0; n <= packet.size(); ++n) {
    const ParseResult want = n < end ? ParseResult::truncated : ParseResult::ok;
    EXPECT_EQ(parse(packet.substr(0, n)), want)
        << "cut after " << n << " bytes: \"" << packet.substr(0, n) << "\"";
  }
}

TEST(RsiMalformedPackets, EveryCutOfARealLayoutIsTruncated) {
  expect_every_cut_truncated(samples::kKrc4);
  expect_every_cut_truncated(samples::kCaptureShape);
  expect_every_cut_truncated(samples::kPretty);
  expect_every_cut_truncated(samples::kSimulator);
  expect_every_cut_truncated(samples::kKrc2First);
  expect_every_cut_truncated(
      "<?xml version='1.0'?><Rob><!-- c --><EStr>a &amp; &#65;<![CDATA[x]]></EStr>"
      "<?pi data?><IPOC>1</IPOC></Rob>");
}

TEST(RsiMalformedPackets, RefusesDatagramsAboveTheLimitButTakesOneAtIt) {
  const std::string head = "<Rob><!--";
  const std::string tail = "--><IPOC>1</IPOC></Rob>";
  const std::string at_limit =
      head + std::string(kMaxPacketBytes - head.size() - tail.size(), 'x') + tail;
  ASSERT_EQ(at_limit.size(), kMaxPacketBytes);
  EXPECT_EQ(parse(at_limit), ParseResult::ok);
  EXPECT_EQ(parse(at_limit + "\n"), ParseResult::oversized);
  EXPECT_EQ(parse(std::string(1 << 20, '<')), ParseResult::oversized);
}

TEST(RsiMalformedPackets, ReportsAMissingIpoc) {
  EXPECT_EQ(parse(R"(<Rob Type="KUKA"><RIst X="1" Y="2" Z="3" A="4" B="5" C="6"/></Rob>)"),
            ParseResult::missing_ipoc);
  EXPECT_EQ(parse("<Rob/>"), ParseResult::missing_ipoc);
  EXPECT_EQ(parse("<Rob><Ipoc>1</Ipoc></Rob>"), ParseResult::missing_ipoc);  // case matters
  EXPECT_EQ(parse(R"(<Rob IPOC="1"></Rob>)"), ParseResult::missing_ipoc);
}

// A bad value in a tag or a field group: the packet is still ok (its framing and IPOC are
// good, so it is answered), only that value is marked invalid, with the reason.
RobotPacket with_bad_value(std::string_view inside, ParseResult problem) {
  RobotPacket p;
  EXPECT_EQ(parse_robot_packet(with(inside), kTags, p), ParseResult::ok) << inside;
  EXPECT_EQ(p.value_problem, problem) << inside;
  EXPECT_EQ(p.ipoc, 1U) << inside;
  return p;
}

TEST(RsiMalformedPackets, ABadValueInvalidatesOnlyItself) {
  EXPECT_TRUE(
      with_bad_value(R"(<RIst X="abc" Y="2" Z="3" A="4" B="5" C="6"/>)", ParseResult::not_numeric)
          .rist_invalid);
  EXPECT_TRUE(
      with_bad_value(R"(<RIst X="1,5" Y="2" Z="3" A="4" B="5" C="6"/>)", ParseResult::not_numeric)
          .rist_invalid);
  EXPECT_TRUE(with_bad_value(R"(<AIPos A1="1" A2="2" A3="3" A4="4" A5="5" A6=""/>)",
                             ParseResult::not_numeric)
                  .aipos_invalid);
  EXPECT_TRUE(with_bad_value(R"(<ASPos A1="0x10" A2="2" A3="3" A4="4" A5="5" A6="6"/>)",
                             ParseResult::not_numeric)
                  .aspos_invalid);
  EXPECT_TRUE(
      with_bad_value(R"(<RSol X="+-1" Y="2" Z="3" A="4" B="5" C="6"/>)", ParseResult::not_numeric)
          .rsol_invalid);
  EXPECT_TRUE(
      with_bad_value(R"(<RSol X="1 2" Y="2" Z="3" A="4" B="5" C="6"/>)", ParseResult::not_numeric)
          .rsol_invalid);
  const RobotPacket delay = with_bad_value(R"(<Delay D="1.5"/>)", ParseResult::not_numeric);
  EXPECT_TRUE(delay.delay_invalid);
  EXPECT_FALSE(delay.has_delay);
  const RobotPacket digout =
      with_bad_value(R"(<Digout o1="on" o2="7"/>)", ParseResult::not_numeric);
  EXPECT_EQ(digout.tag_invalid, 1U);  // o1 only
  EXPECT_EQ(digout.tag_present, 2U);  // o2 still read
  EXPECT_EQ(digout.tag_values[1], 7.0);
  EXPECT_EQ(with_bad_value(R"(<DiL>five</DiL>)", ParseResult::not_numeric).tag_invalid, 4U);
  EXPECT_EQ(with_bad_value(R"(<DiL/>)", ParseResult::not_numeric).tag_invalid, 4U);
  EXPECT_EQ(with_bad_value(R"(<DiL>&#53;</DiL>)", ParseResult::not_numeric).tag_invalid, 4U);
  EXPECT_EQ(with_bad_value(R"(<DiL>1</DiL><DiL>2</DiL>)", ParseResult::malformed).tag_invalid, 4U);
  const RobotPacket cut = with_bad_value(R"(<RIst X="1" Y="2" Z="3" A="4" B="5"/>)",
                                         ParseResult::malformed);  // no C: not a usable pose
  EXPECT_TRUE(cut.rist_invalid);
  EXPECT_FALSE(cut.has_rist);
  const RobotPacket twice = with_bad_value(
      R"(<RIst X="1" Y="2" Z="3" A="4" B="5" C="6"/><RIst X="1" Y="2" Z="3" A="4" B="5" C="6"/>)",
      ParseResult::malformed);
  EXPECT_TRUE(twice.rist_invalid);
  EXPECT_FALSE(twice.has_rist);
}

TEST(RsiMalformedPackets, RefusesAnIpocThatIsNotAnUnsignedNumber) {
  for (const char* ipoc :
       {"12a", "-1", "1.5", "1e3", "", " ", "18446744073709551616", "+", "0x10", "1 2"}) {
    EXPECT_EQ(parse("<Rob><IPOC>" + std::string(ipoc) + "</IPOC></Rob>"), ParseResult::not_numeric)
        << "IPOC \"" << ipoc << "\"";
  }
  EXPECT_EQ(parse("<Rob><IPOC/></Rob>"), ParseResult::not_numeric);
  EXPECT_EQ(parse("<Rob><IPOC>12<!-- split -->34</IPOC></Rob>"), ParseResult::not_numeric);
  EXPECT_EQ(parse("<Rob><IPOC>12<b/></IPOC></Rob>"), ParseResult::not_numeric);
  EXPECT_EQ(parse("<Rob><IPOC>1</IPOC><IPOC>2</IPOC></Rob>"), ParseResult::malformed);
}

TEST(RsiMalformedPackets, MarksNanAndInfinityInvalid) {
  for (const char* value :
       {"nan", "NaN", "-nan", "inf", "-inf", "+inf", "Infinity", "1e999", "-1e400"}) {
    const RobotPacket p = with_bad_value(
        "<RIst X=\"" + std::string(value) + "\" Y=\"2\" Z=\"3\" A=\"4\" B=\"5\" C=\"6\"/>",
        ParseResult::non_finite);
    EXPECT_TRUE(p.rist_invalid) << value;
    EXPECT_FALSE(p.has_rist) << value;
  }
  EXPECT_EQ(with_bad_value(R"(<Digout o2="nan"/>)", ParseResult::non_finite).tag_invalid, 2U);
  EXPECT_EQ(with_bad_value(R"(<DiL>inf</DiL>)", ParseResult::non_finite).tag_invalid, 4U);
  // Not needed, so not checked.
  EXPECT_EQ(with_bad_value(R"(<Digout o3="nan"/><Other>inf</Other>)", ParseResult::ok).tag_invalid,
            0U);
}

TEST(RsiMalformedPackets, ReportsDuplicateAttributes) {
  EXPECT_EQ(parse(with(R"(<RIst X="1" Y="2" Z="3" A="4" B="5" C="6" X="1"/>)")),
            ParseResult::duplicate_attribute);
  EXPECT_EQ(parse(R"(<Rob Type="KUKA" Type="KUKA"><IPOC>1</IPOC></Rob>)"),
            ParseResult::duplicate_attribute);
  EXPECT_EQ(parse(with(R"(<Unknown a="1" b="2" a='3'/>)")), ParseResult::duplicate_attribute);
  EXPECT_EQ(parse(with(R"(<Ext><Inner a="1" a="1"/></Ext>)")), ParseResult::duplicate_attribute);
}

// `levels` elements nested inside the root.
std::string nested(std::size_t levels) {
  std::string open;
  std::string close;
  for (std::size_t i = 0; i < levels; ++i) {
    open += "<E" + std::to_string(i) + ">";
    close.insert(0, "</E" + std::to_string(i) + ">");
  }
  return with(open + close);
}

TEST(RsiMalformedPackets, RefusesNestingBeyondTheLimit) {
  EXPECT_EQ(parse(nested(kMaxDepth - 1)), ParseResult::ok);  // with the root: kMaxDepth
  EXPECT_EQ(parse(nested(kMaxDepth)), ParseResult::too_deep);
  EXPECT_EQ(parse(nested(100)), ParseResult::too_deep);
}

TEST(RsiMalformedPackets, RefusesAnotherRoot) {
  EXPECT_EQ(parse(samples::kSenDocs), ParseResult::wrong_root);
  EXPECT_EQ(parse("<rob><IPOC>1</IPOC></rob>"), ParseResult::wrong_root);
  EXPECT_EQ(parse("<Robot><IPOC>1</IPOC></Robot>"), ParseResult::wrong_root);
  EXPECT_EQ(parse("<Dat TaskType=\"b\"><Rob><IPOC>1</IPOC></Rob></Dat>"), ParseResult::wrong_root);
}

TEST(RsiMalformedPackets, RefusesMismatchedAndBrokenTags) {
  EXPECT_EQ(parse("<Rob><DiL>1</DiO><IPOC>1</IPOC></Rob>"), ParseResult::malformed);
  EXPECT_EQ(parse("<Rob><IPOC>1</IPOC></rob>"), ParseResult::malformed);
  EXPECT_EQ(parse("<Rob><A><B></A></B><IPOC>1</IPOC></Rob>"), ParseResult::malformed);
  EXPECT_EQ(parse("<Rob><IPOC>1</IPOC></Rob x>"), ParseResult::malformed);
  EXPECT_EQ(parse(with("<1a/>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("< A/>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<A b=1/>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<A b/>")), ParseResult::malformed);
  EXPECT_EQ(parse(with(R"(<A b="1"c="2"/>)")), ParseResult::malformed);
  EXPECT_EQ(parse(with(R"(<A b="<"/>)")), ParseResult::malformed);
  EXPECT_EQ(parse(with(R"(<A b="1" / >)")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<A\xC3\xA4/>")), ParseResult::malformed);  // non-ASCII name
}

TEST(RsiMalformedPackets, RefusesBadCharactersAndReferences) {
  EXPECT_EQ(parse(with("<EStr>a & b</EStr>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<EStr>&nbsp;</EStr>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<EStr>&#0;</EStr>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<EStr>&#x110000;</EStr>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<EStr>&#99999999999999999999;</EStr>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<EStr>&#;</EStr>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<EStr>a]]>b</EStr>")), ParseResult::malformed);
  EXPECT_EQ(parse(with(std::string("<EStr>a\x01</EStr>"))), ParseResult::malformed);
  EXPECT_EQ(parse(with(std::string("<EStr>a\0b</EStr>", 14))), ParseResult::malformed);
  EXPECT_EQ(parse(with(R"(<A b="x &amp y"/>)")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<!-- a -- b -->")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<!DOCTYPE x>")), ParseResult::malformed);
  EXPECT_EQ(parse(with("<![CDATA[x]]>")), ParseResult::ok);  // CDATA is fine in content
}

TEST(RsiMalformedPackets, RefusesJunkAroundTheRoot) {
  const std::string good(samples::kKrc4);
  EXPECT_EQ(parse(good + "x"), ParseResult::malformed);
  EXPECT_EQ(parse(good + good), ParseResult::malformed);
  EXPECT_EQ(parse(good + std::string(1, '\0')), ParseResult::malformed);
  EXPECT_EQ(parse("x" + good), ParseResult::malformed);
  EXPECT_EQ(parse("<!DOCTYPE Rob>" + good), ParseResult::malformed);
  EXPECT_EQ(parse(" <?xml version=\"1.0\"?>" + good), ParseResult::malformed);  // not first
  EXPECT_EQ(parse(good + "<?xml version=\"1.0\"?>"), ParseResult::malformed);
  EXPECT_EQ(parse(good + "\r\n<!-- done -->\n<?pi ok?> "), ParseResult::ok);
  EXPECT_EQ(parse(good + "<"), ParseResult::truncated);
}

TEST(RsiMalformedPackets, IncompleteOrRepeatedElementsInvalidateOnlyThemselves) {
  EXPECT_TRUE(with_bad_value(R"(<AIPos A1="1"/>)", ParseResult::malformed).aipos_invalid);
  EXPECT_TRUE(with_bad_value(R"(<Delay/>)", ParseResult::malformed).delay_invalid);
  EXPECT_TRUE(
      with_bad_value(R"(<Delay D="1"/><Delay D="2"/>)", ParseResult::malformed).delay_invalid);
  EXPECT_EQ(
      with_bad_value(R"(<Digout o1="1"/><Digout o1="1"/>)", ParseResult::malformed).tag_invalid,
      1U);
  EXPECT_EQ(with_bad_value(R"(<Digout o1="1"/><Digout o2="1"/>)", ParseResult::ok).tag_present, 3U);
  // Which IPOC would be echoed? That packet cannot be answered.
  EXPECT_EQ(parse("<Rob><IPOC>1</IPOC><IPOC>1</IPOC></Rob>"), ParseResult::malformed);
}

TEST(RsiMalformedPackets, RefusesMoreAttributesThanTheLimit) {
  std::string many = "<Tech";
  for (std::size_t i = 0; i < kMaxAttributesPerElement; ++i) {
    many += " C" + std::to_string(i) + "=\"0\"";
  }
  EXPECT_EQ(parse(with(many + "/>")), ParseResult::ok);
  EXPECT_EQ(parse(with(many + " Cx=\"0\"/>")), ParseResult::malformed);
}

TEST(RsiMalformedPackets, ReportsStructureBeforeIpocAndValuesNeverRefuseAPacket) {
  EXPECT_EQ(parse(R"(<Rob><RIst X="abc" Y="2")"), ParseResult::truncated);
  EXPECT_EQ(parse(R"(<Rob><DiL>x</DiL><IPOC>1</IPOC></Rob><junk/>)"), ParseResult::malformed);
  EXPECT_EQ(parse(R"(<Rob><DiL>x</DiL><A a="1" a="2"/><IPOC>1</IPOC></Rob>)"),
            ParseResult::duplicate_attribute);
  RobotPacket p;
  EXPECT_EQ(
      parse_robot_packet(R"(<Rob><DiL>x</DiL><Digout o1="nan"/><IPOC>1</IPOC></Rob>)", kTags, p),
      ParseResult::ok);
  EXPECT_EQ(p.value_problem, ParseResult::not_numeric);  // the first value problem
  EXPECT_EQ(p.tag_invalid, 5U);
  EXPECT_EQ(parse(R"(<Rob><DiL>x</DiL></Rob>)"), ParseResult::missing_ipoc);
  EXPECT_EQ(parse(R"(<Rob><DiL>x</DiL><IPOC>x</IPOC></Rob>)"), ParseResult::not_numeric);
}

TEST(RsiMalformedPackets, LeavesNoValuesBehindOnFailure) {
  RobotPacket p;
  ASSERT_EQ(parse_robot_packet(samples::kKrc4, kTags, p), ParseResult::ok);
  ASSERT_EQ(parse_robot_packet(samples::kKrc4.substr(0, 200), kTags, p), ParseResult::truncated);
  EXPECT_FALSE(p.has_rist);
  EXPECT_EQ(p.rist[0], 0.0);
  EXPECT_EQ(p.ipoc, 0U);
  EXPECT_EQ(p.tag_present, 0U);
}

TEST(RsiParseResult, HasShortStableNames) {
  EXPECT_EQ(to_string(ParseResult::ok), "ok");
  EXPECT_EQ(to_string(ParseResult::truncated), "truncated");
  EXPECT_EQ(to_string(ParseResult::oversized), "oversized");
  EXPECT_EQ(to_string(ParseResult::wrong_root), "wrong_root");
  EXPECT_EQ(to_string(ParseResult::missing_ipoc), "missing_ipoc");
  EXPECT_EQ(to_string(ParseResult::not_numeric), "not_numeric");
  EXPECT_EQ(to_string(ParseResult::non_finite), "non_finite");
  EXPECT_EQ(to_string(ParseResult::duplicate_attribute), "duplicate_attribute");
  EXPECT_EQ(to_string(ParseResult::too_deep), "too_deep");
  EXPECT_EQ(to_string(ParseResult::malformed), "malformed");
}

}  // namespace
}  // namespace mpos::rsi

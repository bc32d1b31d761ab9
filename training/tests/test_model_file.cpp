#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mpos/training/file_error.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/solver.hpp"
#include "trace_builder.hpp"

namespace mpos {
namespace {

Solution small_solution() {
  const Eigen::MatrixXd dr = testing::training_moves(2, 100, 5.0);
  Eigen::MatrixXd g(2, 3);
  g << 1.0, 0.1, 0.3, -0.2, 1.0, 0.5;
  return solve(testing::trace_from_deltas({Dof::X, Dof::Z}, dr, dr * g));
}

ModelProvenance provenance() {
  ModelProvenance p;
  p.source_trace = "traces/cell1.csv";
  p.trace_digest = "0123456789abcdef";
  p.created = "2026-12-13T09:00:00Z";
  return p;
}

void expect_error(const std::string& text, const std::string& what) {
  try {
    parse_model(text, "model.json");
    FAIL() << "accepted: " << what;
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("model.json", 0), 0U) << e.what();
  }
}

TEST(ModelFile, HasEveryRequiredKeyInTheDocumentedShape) {
  const nlohmann::json doc = nlohmann::json::parse(format_model(small_solution(), provenance()));
  for (const char* key :
       {"format", "dof", "signals", "nominal_r", "nominal_s", "jacobian", "r2", "r2_total",
        "singular_values", "samples_used", "samples_excluded", "source_trace", "created"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  EXPECT_EQ(doc["format"], "mpos-model v1");
  EXPECT_EQ(doc["dof"], nlohmann::json::parse(R"(["X","Z"])"));
  ASSERT_EQ(doc["jacobian"].size(), 3U);     // one row per signal
  EXPECT_EQ(doc["jacobian"][0].size(), 2U);  // one column per DOF
  EXPECT_EQ(doc["samples_used"], 200);
}

TEST(ModelFile, RoundTripsTheModel) {
  const Solution s = small_solution();
  const Model m = parse_model(format_model(s, provenance()), "model.json");
  EXPECT_EQ(m.dofs, s.dofs);
  EXPECT_EQ(m.signals, s.signals);
  EXPECT_EQ(m.jacobian, s.jacobian);  // exact: JSON doubles are written to round-trip
  EXPECT_EQ(m.nominal_r, s.nominal_r);
  EXPECT_EQ(m.nominal_s, s.nominal_s);
  EXPECT_EQ(m.r2, s.r2);
  EXPECT_EQ(m.samples_used, s.samples_used);
  EXPECT_EQ(m.source_trace, "traces/cell1.csv");
}

TEST(ModelFile, RecordsTheAlignmentAndLoadsFilesWithoutIt) {
  Solution s = small_solution();
  ASSERT_TRUE(s.alignment);
  s.alignment->applied = true;
  s.alignment->delay_s = 0.0061;
  s.alignment->delay_cycles = 0.0061 / 0.012;
  s.alignment->cycle_s = 0.012;
  s.alignment->backlash << 0.15, 0.3;
  const std::string text = format_model(s, provenance());
  const nlohmann::json doc = nlohmann::json::parse(text);
  EXPECT_EQ(doc["options"]["align"], true);
  EXPECT_EQ(doc["alignment"]["dof"], nlohmann::json::parse(R"(["X","Z"])"));
  const Model m = parse_model(text, "model.json");
  EXPECT_TRUE(m.align);
  ASSERT_TRUE(m.alignment);
  EXPECT_TRUE(m.alignment->applied);
  EXPECT_EQ(m.alignment->delay_s, 0.0061);
  EXPECT_DOUBLE_EQ(m.alignment->delay_cycles, 0.0061 / 0.012);
  EXPECT_EQ(m.alignment->dofs, s.dofs);
  EXPECT_EQ(m.alignment->backlash, s.alignment->backlash);

  // A model written before the alignment existed: solved plain, no alignment key.
  nlohmann::json old = doc;
  old.erase("alignment");
  old["options"].erase("align");
  const Model plain = parse_model(old.dump(), "model.json");
  EXPECT_FALSE(plain.align);
  EXPECT_FALSE(plain.alignment);

  nlohmann::json bad = doc;
  bad["alignment"]["backlash"][1] = -0.1;
  expect_error(bad.dump(), "alignment.backlash");
  bad = doc;
  bad["alignment"]["dof"][0] = "Q";
  expect_error(bad.dump(), "unknown DOF \"Q\"");
  bad = doc;
  bad["alignment"]["backlash"] = {0.1};
  expect_error(bad.dump(), "key 'alignment'");
  bad = doc;
  bad["options"]["align"] = "yes";
  expect_error(bad.dump(), "options.align");
}

TEST(ModelFile, RejectsBrokenFiles) {
  const std::string good = format_model(small_solution(), provenance());
  expect_error("{ \"format\": ", "not valid JSON");
  expect_error("[1, 2]", "expected a JSON object");
  auto changed = [&](const char* key, const nlohmann::json& value) {
    nlohmann::json doc = nlohmann::json::parse(good);
    if (value.is_discarded()) {
      doc.erase(key);
    } else {
      doc[key] = value;
    }
    return doc.dump();
  };
  expect_error(changed("format", "mpos-model v9"), "key 'format'");
  expect_error(changed("jacobian", nlohmann::json::value_t::discarded),
               "missing the required key 'jacobian'");
  expect_error(changed("jacobian", nlohmann::json::parse("[[1,2],[3,4]]")), "expected 3 rows");
  expect_error(changed("jacobian", nlohmann::json::parse("[[1,2],[3,4],[5]]")), "row 3");
  expect_error(changed("jacobian", nlohmann::json::parse("[[1,2],[3,4],[5,\"x\"]]")),
               "finite number");
  expect_error(changed("dof", nlohmann::json::parse("[\"X\",\"Q\"]")), "unknown DOF 'Q'");
  expect_error(changed("nominal_s", nlohmann::json::parse("[1,2]")), "key 'nominal_s'");
  expect_error(changed("samples_used", -4), "key 'samples_used'");
}

TEST(ModelFile, SyntaxErrorsGiveLineAndColumn) {
  try {
    parse_model("{\n  \"format\": \"mpos-model v1\",\n  \"dof\": [\"X\" \"Y\"]\n}", "m.json");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 3U) << e.what();
    EXPECT_GT(e.column(), 0U);
  }
}

TEST(ModelFile, WriteIsAtomicAndReadable) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("mpos_model_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "model.json";
  {
    std::ofstream old(path);
    old << "old content";
  }
  write_model(path, small_solution(), provenance());
  EXPECT_EQ(read_model(path).dofs.size(), 2U);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
  EXPECT_THROW(write_model(dir / "no" / "model.json", small_solution(), provenance()),
               std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(ModelFile, DigestChangesWithTheContent) {
  const auto path =
      std::filesystem::temp_directory_path() / ("mpos_digest_" + std::to_string(::getpid()));
  {
    std::ofstream f(path);
    f << "abc";
  }
  const std::string a = file_digest(path);
  {
    std::ofstream f(path);
    f << "abd";
  }
  EXPECT_EQ(a.size(), 16U);
  EXPECT_NE(a, file_digest(path));
  // FNV-1a 64 of "abc" is e71fa2190541574b.
  {
    std::ofstream f(path);
    f << "abc";
  }
  EXPECT_EQ(file_digest(path), "e71fa2190541574b");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mpos

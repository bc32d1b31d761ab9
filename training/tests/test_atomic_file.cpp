// mpos's one atomic file write (traces, models, `mpos record`'s CSV, `mpos plot`'s PNG, the
// simulators' logs): its temporary file is named after the target and the writer's pid,
// `.<name>.tmp.<pid>.<n>`, so that one left by a killed writer is recognised and removed by the
// next write of the same target; it is removed on every failure; files get 0644 less the umask.

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "temp_dir.hpp"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "mpos/training/atomic_file.hpp"
#include "mpos/training/model_file.hpp"
#include "mpos/training/solver.hpp"
#include "mpos/training/trace.hpp"
#include "trace_builder.hpp"

namespace mpos {
namespace {

namespace fs = std::filesystem;

using test::TempDir;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.insert(e.path().filename().string());
  }
  return names;
}

// The pid of a process that has exited and been reaped: what a killed writer leaves behind.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(AtomicFile, RemovesTheTargetsTemporaryFilesLeftByDeadWriters) {
  const TempDir dir;
  const std::string dead = std::to_string(dead_pid());
  const std::string alive = std::to_string(::getppid());  // our parent: another live process
  const std::string self = std::to_string(::getpid());
  const std::set<std::string> stale{".t.csv.tmp." + dead + ".0", ".t.csv.tmp." + dead};
  const std::set<std::string> kept{
      ".t.csv.tmp." + alive + ".0",     // a write in progress in another process
      ".t.csv.tmp." + self + ".7",      // ... or in this one
      ".other.csv.tmp." + dead + ".0",  // another target's
      ".t.csv.tmp." + dead + ".x",      // not the pattern
      ".t.csv.tmp.x" + dead,            // not the pattern
      ".t.csv.tmp-Ab12Cd",              // the old mkstemp name: no pid to test
      "t.csv.tmp." + dead + ".0",       // not hidden: not ours
  };
  for (const std::string& name : stale) {
    write_text(dir / name, "# mpos-trace v1\n# dof: X\n0.1,2");  // the start of a cut write
  }
  for (const std::string& name : kept) {
    write_text(dir / name, "x");
  }
  write_file_atomically(dir / "t.csv", "new\n");
  EXPECT_EQ(read_text(dir / "t.csv"), "new\n");
  std::set<std::string> expected = kept;
  expected.insert("t.csv");
  EXPECT_EQ(names_in(dir.path()), expected);
}

// A writer killed in the middle of its write (here by the file size limit, SIGXFSZ) leaves its
// temporary file, named with its pid; the next write removes it.
TEST(AtomicFile, AWriteKilledHalfwayLeavesATemporaryFileTheNextWriteRemoves) {
  const TempDir dir;
  const fs::path target = dir / "model.json";
  write_text(target, "old\n");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    const rlimit small{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &small);
    try {
      write_file_atomically(target, std::string(1 << 20, 'x'));
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the writer was not killed (status " << status << ")";
  EXPECT_EQ(WTERMSIG(status), SIGXFSZ);
  EXPECT_EQ(read_text(target), "old\n");  // the target is untouched
  const std::string left = ".model.json.tmp." + std::to_string(pid) + ".";
  const std::set<std::string> after_kill = names_in(dir.path());
  ASSERT_EQ(after_kill.size(), 2U);
  const std::string temp = *after_kill.begin();  // '.' sorts before 'm'
  EXPECT_EQ(temp.rfind(left, 0), 0U) << temp;
  EXPECT_EQ(fs::file_size(dir / temp), 4096U);

  write_file_atomically(target, "new\n");
  EXPECT_EQ(read_text(target), "new\n");
  EXPECT_EQ(names_in(dir.path()), std::set<std::string>{"model.json"});
}

TEST(AtomicFile, StreamsAndPublishesOnlyOnCommit) {
  const TempDir dir;
  const fs::path target = dir / "cycles.csv";
  write_text(target, "old\n");
  {
    AtomicFile file(target);
    EXPECT_EQ(file.target(), target);
    EXPECT_EQ(file.temp_path().parent_path(), dir.path());
    EXPECT_EQ(file.temp_path().filename().string().rfind(
                  ".cycles.csv.tmp." + std::to_string(::getpid()) + ".", 0),
              0U);
    file.stream() << "a,b\n";
    for (int i = 0; i < 100000; ++i) {  // more than the stream's buffer
      file.stream() << i << ',' << i * 2 << '\n';
    }
    file.write("end\n");
    EXPECT_TRUE(file.good());
    EXPECT_EQ(read_text(target), "old\n");  // nothing published yet
    file.commit();
  }
  const std::string text = read_text(target);
  EXPECT_EQ(text.rfind("a,b\n0,0\n1,2\n", 0), 0U);
  EXPECT_TRUE(text.ends_with("99999,199998\nend\n"));
  EXPECT_EQ(names_in(dir.path()), std::set<std::string>{"cycles.csv"});
}

TEST(AtomicFile, WithoutACommitTheTemporaryFileGoesAndTheTargetStays) {
  const TempDir dir;
  write_text(dir / "t.csv", "old\n");
  {
    AtomicFile file(dir / "t.csv");
    file.write("half a fi");
    EXPECT_EQ(names_in(dir.path()).size(), 2U);
  }
  EXPECT_EQ(read_text(dir / "t.csv"), "old\n");
  EXPECT_EQ(names_in(dir.path()), std::set<std::string>{"t.csv"});
}

// A failed rename (here: the target is a directory) removes the temporary file at once.
TEST(AtomicFile, AFailedCommitRemovesTheTemporaryFileAndNamesTheStep) {
  const TempDir dir;
  fs::create_directory(dir / "taken");
  fs::create_directory(dir / "taken" / "inside");  // not empty: rename over it fails
  AtomicFile file(dir / "taken");
  file.write("x");
  try {
    file.commit();
    FAIL() << "commit over a non-empty directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + (dir / "taken").string() + ": renaming"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(names_in(dir.path()), std::set<std::string>{"taken"});
  EXPECT_THROW(file.commit(), std::runtime_error);
}

TEST(AtomicFile, ADirectoryThatCannotBeWrittenIsNamed) {
  try {
    write_file_atomically("/nonexistent-dir/x.csv", "x");
    FAIL() << "wrote into a directory that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write /nonexistent-dir/x.csv: creating a "
                                         "temporary file beside it"),
              std::string::npos)
        << e.what();
  }
}

// One permission policy: 0644 less the umask, also for a target that had another mode.
TEST(AtomicFile, FilesGetMode0644LessTheUmask) {
  const TempDir dir;
  write_text(dir / "old", "x");
  fs::permissions(dir / "old", fs::perms::owner_read);
  const mode_t before = ::umask(022);
  write_file_atomically(dir / "a", "x");
  write_file_atomically(dir / "old", "y");
  ::umask(077);
  write_file_atomically(dir / "b", "x");
  ::umask(before);
  const auto mode = [](const fs::path& p) { return fs::status(p).permissions() & fs::perms::all; };
  using P = fs::perms;
  EXPECT_EQ(mode(dir / "a"), P::owner_read | P::owner_write | P::group_read | P::others_read);
  EXPECT_EQ(mode(dir / "old"), P::owner_read | P::owner_write | P::group_read | P::others_read);
  EXPECT_EQ(mode(dir / "b"), P::owner_read | P::owner_write);
}

// A program that writes a file by name (the plot script) writes the temporary file; commit()
// publishes what it wrote.
TEST(AtomicFile, AnotherWriterMayFillTheTemporaryFile) {
  const TempDir dir;
  AtomicFile file(dir / "plot.png");
  write_text(file.temp_path(), "\x89PNG...");
  file.commit();
  EXPECT_EQ(read_text(dir / "plot.png"), "\x89PNG...");
  EXPECT_EQ(names_in(dir.path()), std::set<std::string>{"plot.png"});
}

// The two writers that use it: traces and models.
TEST(AtomicFile, TraceAndModelWritersRemoveTheirStaleTemporaryFiles) {
  const TempDir dir;
  const std::string dead = std::to_string(dead_pid());
  write_text(dir / (".trace.csv.tmp." + dead + ".0"), "# mpos-trace v1\n");
  write_text(dir / (".model.json.tmp." + dead + ".3"), "{\"format\": ");
  const Eigen::MatrixXd dr = testing::training_moves(2, 100, 5.0);
  Eigen::MatrixXd g(2, 3);
  g << 1.0, 0.1, 0.3, -0.2, 1.0, 0.5;
  const Trace trace = testing::trace_from_deltas({Dof::X, Dof::Z}, dr, dr * g);
  write_trace(dir / "trace.csv", trace);
  ModelProvenance provenance;
  provenance.source_trace = (dir / "trace.csv").string();
  write_model(dir / "model.json", solve(trace), provenance);
  EXPECT_EQ(names_in(dir.path()), (std::set<std::string>{"model.json", "trace.csv"}));
}

}  // namespace
}  // namespace mpos

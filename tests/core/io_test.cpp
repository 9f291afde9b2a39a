#include "brdfkit/core/io.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace brdfkit;

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("brdfkit_io_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int temporaries_in(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".brdfkit-", 0) == 0) ++n;
  return n;
}

TEST(WriteAtomically, DoesNotFollowALinkPlantedAtTheTemporaryName) {
  // the temporary name used to be ".<stem>.tmp<pid><ext>": a link there redirected the write
  const fs::path d = fresh_dir("link");
  const fs::path victim = d / "victim.txt";
  std::ofstream(victim) << "precious\n";
  fs::create_symlink(victim, d / (".out.tmp" + std::to_string(::getpid()) + ".txt"));
  core::write_file_atomically(d / "out.txt", "new\n");
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_EQ(slurp(d / "out.txt"), "new\n");
  EXPECT_FALSE(fs::is_symlink(d / "out.txt"));
  fs::remove_all(d);
}

TEST(WriteAtomically, AFailedWriterLeavesTheOldFileAndNoTemporary) {
  const fs::path d = fresh_dir("fail");
  std::ofstream(d / "out.txt") << "old\n";
  EXPECT_THROW(core::write_atomically(d / "out.txt",
                                      [](const fs::path&) { throw std::runtime_error("no"); }),
               std::runtime_error);
  EXPECT_EQ(slurp(d / "out.txt"), "old\n");
  EXPECT_EQ(temporaries_in(d), 0);
  fs::remove_all(d);
}

TEST(OutputTransaction, NothingIsReplacedUnlessEveryOutputWasWritten) {
  const fs::path d = fresh_dir("tx");
  std::ofstream(d / "a.txt") << "old a\n";
  try {
    core::OutputTransaction tx;
    core::write_file_atomically(d / "a.txt", "new a\n");
    core::write_file_atomically(d / "no_such_dir" / "b.txt", "new b\n");
    tx.commit();
    FAIL() << "the second write should have failed";
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(slurp(d / "a.txt"), "old a\n");
  EXPECT_EQ(temporaries_in(d), 0);
  {
    core::OutputTransaction tx;
    core::write_file_atomically(d / "a.txt", "new a\n");
    core::write_file_atomically(d / "b.txt", "new b\n");
    EXPECT_EQ(slurp(d / "a.txt"), "old a\n");  // not before commit
    tx.commit();
  }
  EXPECT_EQ(slurp(d / "a.txt"), "new a\n");
  EXPECT_EQ(slurp(d / "b.txt"), "new b\n");
  fs::remove_all(d);
}

TEST(OutputTransaction, ARenameThatFailsPutsBackWhatWasReplaced) {
  // the second output's folder vanishes after its temporary was written: its rename fails after
  // the first output was replaced, which must then hold its old content again
  const fs::path d = fresh_dir("rollback");
  fs::create_directories(d / "sub");
  std::ofstream(d / "a.txt") << "old a\n";
  std::ofstream(d / "c.txt") << "old c\n";
  try {
    core::OutputTransaction tx;
    core::write_file_atomically(d / "a.txt", "new a\n");
    core::write_file_atomically(d / "new.txt", "new\n");  // had no old file: removed again
    core::write_file_atomically(d / "sub" / "b.txt", "new b\n");
    core::write_file_atomically(d / "c.txt", "new c\n");
    fs::remove_all(d / "sub");
    tx.commit();
    FAIL() << "the rename into the removed folder should have failed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sub/b.txt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(d / "a.txt"), "old a\n");
  EXPECT_EQ(slurp(d / "c.txt"), "old c\n");
  EXPECT_FALSE(fs::exists(d / "new.txt"));
  EXPECT_EQ(temporaries_in(d), 0);  // no temporary, no backup
  fs::remove_all(d);
}

TEST(OutputTransaction, RefusesAnInputAndTwoOutputsOnOneFile) {
  const fs::path d = fresh_dir("refuse");
  std::ofstream(d / "in.txt") << "input\n";
  core::note_input(d / "in.txt");
  EXPECT_THROW(core::write_file_atomically(d / "in.txt", "x"), std::runtime_error);
  EXPECT_EQ(slurp(d / "in.txt"), "input\n");
  fs::create_directories(d / "sub");
  try {
    core::OutputTransaction tx;
    core::write_file_atomically(d / "out.txt", "one\n");
    core::write_file_atomically(d / "sub" / ".." / "out.txt", "two\n");
    tx.commit();
    FAIL() << "two outputs on one file should be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("are the same file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "out.txt"));
  EXPECT_EQ(temporaries_in(d), 0);
  fs::remove_all(d);
}

TEST(WriteAtomically, ASignalDuringTheWriteRemovesTheTemporary) {
  const fs::path d = fresh_dir("signal");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    core::write_atomically(d / "out.txt", [](const fs::path& tmp) {
      std::ofstream(tmp) << "partial";
      ::kill(::getpid(), SIGTERM);
    });
    ::_exit(0);  // not reached: SIGTERM ends the process
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  EXPECT_EQ(temporaries_in(d), 0);
  EXPECT_FALSE(fs::exists(d / "out.txt"));
  fs::remove_all(d);
}

}  // namespace

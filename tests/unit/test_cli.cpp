// The command line every main shares (swarmnet/cli.hpp, no DDS): a Command says its program's name
// and synopsis once, for --help, the parse's errors and the usage errors after it.
#include "swarmnet/cli.hpp"

#include <catch2/catch.hpp>

#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace po = boost::program_options;

/// What `body` writes to `stream` (std::cout or std::cerr).
template <typename F>
std::string captured(std::ostream& stream, F&& body) {
  std::ostringstream text;
  std::streambuf* const old = stream.rdbuf(text.rdbuf());
  body();
  stream.rdbuf(old);
  return text.str();
}

/// argv for `words`, the program's name first.
struct Argv {
  explicit Argv(std::vector<std::string> words) : words_(std::move(words)) {
    for (auto& w : words_) {
      ptrs_.push_back(w.data());
    }
  }
  int argc() const { return static_cast<int>(ptrs_.size()); }
  char** argv() { return ptrs_.data(); }

 private:
  std::vector<std::string> words_;
  std::vector<char*> ptrs_;
};

} // namespace

TEST_CASE("cli: a Command's usage error names its program and synopsis", "[cli]") {
  const swarmnet::cli::Command cmd("swarm-x", "--in FILE");
  int rc = 0;
  const std::string err = captured(std::cerr, [&] { rc = cmd.usageError("option '--in' is empty"); });
  CHECK(rc == swarmnet::cli::kUsageError);
  CHECK(err == "swarm-x: error: option '--in' is empty\nusage: swarm-x --in FILE\n(swarm-x --help lists the options)\n");
}

TEST_CASE("cli: a Command parses into its options, '<program> options' their caption", "[cli]") {
  swarmnet::cli::Command cmd("swarm-x", "--in FILE");
  std::string in;
  std::string log_level;
  cmd.options().add_options()("in", po::value<std::string>(&in)->required(), "input file");
  swarmnet::cli::addLogOption(cmd.options(), log_level);

  Argv ok({"swarm-x", "--in", "a.yaml", "--log-level", "warn"});
  CHECK(cmd.parse(ok.argc(), ok.argv(), log_level) == -1);
  CHECK(in == "a.yaml");
  CHECK(log_level == "warn");

  Argv help({"swarm-x", "--help"});
  int rc = -1;
  const std::string out = captured(std::cout, [&] { rc = cmd.parse(help.argc(), help.argv(), log_level); });
  CHECK(rc == 0);
  CHECK(out.rfind("usage: swarm-x --in FILE\n\nswarm-x options:\n", 0) == 0);

  Argv stray({"swarm-x", "--in", "a.yaml", "b.yaml"});
  const std::string err = captured(std::cerr, [&] { rc = cmd.parse(stray.argc(), stray.argv(), log_level); });
  CHECK(rc == swarmnet::cli::kUsageError);
  CHECK(err.rfind("swarm-x: error: ", 0) == 0);
  CHECK(err.find("\nusage: swarm-x --in FILE\n(swarm-x --help lists the options)\n") != std::string::npos);
}

TEST_CASE("cli: a Command's guarded body turns an exception into its program's error and exit 2", "[cli]") {
  const swarmnet::cli::Command cmd("swarm-x", "--in FILE");
  int rc = 0;
  const std::string err = captured(std::cerr, [&] {
    rc = cmd.guarded([]() -> int { throw std::runtime_error("cannot open 'a.yaml'"); });
  });
  CHECK(rc == 2);
  CHECK(err == "swarm-x: error: cannot open 'a.yaml'\n");
  CHECK(cmd.guarded([] { return 7; }) == 7);
}

TEST_CASE("cli: a Command's run parses, then runs the body only when the parse says go on", "[cli]") {
  swarmnet::cli::Command cmd("swarm-x", "--in FILE");
  std::string in;
  std::string log_level = "info";
  cmd.options().add_options()("help,h", "print this help and exit")("in", po::value<std::string>(&in), "input file");
  int ran = 0;
  auto body = [&] {
    ++ran;
    return in == "a.yaml" ? 0 : 1;
  };

  Argv ok({"swarm-x", "--in", "a.yaml"});
  CHECK(cmd.run(ok.argc(), ok.argv(), log_level, body) == 0);
  CHECK(ran == 1);

  Argv help({"swarm-x", "--help"});
  int rc = -1;
  captured(std::cout, [&] { rc = cmd.run(help.argc(), help.argv(), log_level, body); });
  CHECK(rc == 0);
  CHECK(ran == 1);

  Argv bad({"swarm-x", "--out", "b"});
  captured(std::cerr, [&] { rc = cmd.run(bad.argc(), bad.argv(), log_level, body); });
  CHECK(rc == swarmnet::cli::kUsageError);
  CHECK(ran == 1);

  // The check's po::error is a usage error too, and the body does not run.
  const std::string err = captured(std::cerr, [&] {
    rc = cmd.run(ok.argc(), ok.argv(), log_level, body, [] { throw po::error("option '--in' is not allowed here"); });
  });
  CHECK(rc == swarmnet::cli::kUsageError);
  CHECK(ran == 1);
  CHECK(err.rfind("swarm-x: error: option '--in' is not allowed here\nusage: swarm-x --in FILE\n", 0) == 0);
}

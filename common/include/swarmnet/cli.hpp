#pragma once
// What every program's main.cpp shares: the logging option, and one place that turns every
// failure into a clear message and a non-zero exit. No DDS: the programs on the bus add its options
// with swarmnet/dds_cli.hpp, and the tools that need no DDS link none.
#include "swarmnet/scenario.hpp"

#include <boost/program_options.hpp>

#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <string>
#include <utility>

namespace swarmnet::cli {

namespace po = boost::program_options;

/// Exit code for bad options or bad input files.
constexpr int kUsageError = 2;

inline void addLogOption(po::options_description& desc, std::string& log_level) {
  desc.add_options()
      ("help,h", "print this help and exit")
      ("log-level", po::value<std::string>(&log_level)->default_value("info"),
       "trace, debug, info, warn, error, critical or off");
}

/// Checks a log level name before anything else runs (every mode of a program takes --log-level).
inline bool validLogLevel(const std::string& level) {
  for (const char* l : {"trace", "debug", "info", "warn", "warning", "err", "error", "critical", "off"}) {
    if (level == l) {
      return true;
    }
  }
  return false;
}

/// Parses argv into the variables bound in `desc`, then checks `log_level` and runs `check` (which
/// throws po::error for a bad value). Returns -1 to go on, else the exit code (0 after --help,
/// kUsageError with a usage message on bad options).
inline int parse(const char* program, const std::string& synopsis, const po::options_description& desc, int argc,
                 char** argv, const std::string& log_level, const std::function<void()>& check = {}) {
  try {
    po::variables_map vm;
    // No positional arguments: a stray word is an error, not silently ignored.
    po::store(po::command_line_parser(argc, argv).options(desc).positional(po::positional_options_description()).run(), vm);
    if (vm.count("help") != 0) {
      std::cout << "usage: " << program << " " << synopsis << "\n\n" << desc << "\n";
      return 0;
    }
    po::notify(vm);
    if (check) {
      check();
    }
    if (!validLogLevel(log_level)) {
      throw po::error("option '--log-level' must be trace, debug, info, warn, error, critical or off, got '" +
                      log_level + "'");
    }
  } catch (const po::error& e) {
    std::cerr << program << ": error: " << e.what() << "\nusage: " << program << " " << synopsis << "\n"
              << "(" << program << " --help lists the options)\n";
    return kUsageError;
  }
  return -1;
}

/// A bad option value found after parsing: the message, a usage line, and kUsageError.
inline int usageError(const char* program, const std::string& synopsis, const std::string& message) {
  std::cerr << program << ": error: " << message << "\nusage: " << program << " " << synopsis << "\n"
            << "(" << program << " --help lists the options)\n";
  return kUsageError;
}

/// Runs `body`, turning every escaping exception into "<program>: error: <what>" and exit 2.
template <typename F>
int guarded(const char* program, F&& body) {
  try {
    return body();
  } catch (const ScenarioError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << program << ": error: unknown exception\n";
  }
  return kUsageError;
}

/// One program's command line: its name and synopsis, given once, for its options, its parse and
/// every usage message after it (the mains' shared pattern). The options' caption is
/// "<program> options". A process on the bus: swarmnet/dds_cli.hpp's BusCommand.
class Command {
 public:
  Command(const char* program, std::string synopsis)
      : program_(program), synopsis_(std::move(synopsis)), desc_(std::string(program) + " options") {}

  const char* program() const { return program_; }
  const std::string& synopsis() const { return synopsis_; }
  po::options_description& options() { return desc_; }
  const po::options_description& options() const { return desc_; }

  /// cli::parse with this program's name, synopsis and options.
  int parse(int argc, char** argv, const std::string& log_level, const std::function<void()>& check = {}) const {
    return cli::parse(program_, synopsis_, desc_, argc, argv, log_level, check);
  }
  /// cli::usageError with this program's name and synopsis.
  int usageError(const std::string& message) const { return cli::usageError(program_, synopsis_, message); }
  /// cli::guarded with this program's name.
  template <typename F>
  int guarded(F&& body) const {
    return cli::guarded(program_, std::forward<F>(body));
  }
  /// A main's work once its options are declared: the parse (its exit code after --help or a bad
  /// option), else `body()`'s; an exception from either is the program's error and kUsageError.
  template <typename F>
  int run(int argc, char** argv, const std::string& log_level, F&& body, const std::function<void()>& check = {}) const {
    return guarded([&] {
      if (const int rc = parse(argc, argv, log_level, check); rc >= 0) {
        return rc;
      }
      return body();
    });
  }

 private:
  const char* program_;
  std::string synopsis_;
  po::options_description desc_;
};

} // namespace swarmnet::cli

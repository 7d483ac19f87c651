#pragma once
// A whole file as text, for the unit tests that hold files of the tree (docs, scripts, golden
// outputs) to the code. REQUIREs that it opens.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

namespace swarmnet::test {

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  INFO(path);
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace swarmnet::test

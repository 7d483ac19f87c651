#include "swarmnet/agent/id_list.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <vector>

using swarmnet::agent::parseIdList;
using Ids = std::vector<std::uint32_t>;

TEST_CASE("id list: ranges and single ids, ascending", "[id_list]") {
  CHECK(parseIdList("1-3,7") == Ids{1, 2, 3, 7});
  CHECK(parseIdList("9,2-4") == Ids{2, 3, 4, 9});
  CHECK(parseIdList("5") == Ids{5});
  CHECK(parseIdList("100-100") == Ids{100});
  CHECK(parseIdList("1-100").size() == 100);
}

TEST_CASE("id list: what is wrong is said", "[id_list]") {
  auto message = [](const std::string& text) {
    try {
      parseIdList(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message("0") == "'0' in '0' is not a UAV id 1..100000");
  CHECK(message("3-1") == "range '3-1' in '3-1' runs backwards");
  CHECK(message("1,2-4,3") == "UAV 3 is named twice in '1,2-4,3'");
  CHECK(message("a") == "'a' in 'a' is not a UAV id 1..100000");
  CHECK(message("1-") == "'' in '1-' is not a UAV id 1..100000");
  CHECK(message("") == "'' in '' is not a UAV id 1..100000");
  CHECK(message("1,,2") == "'' in '1,,2' is not a UAV id 1..100000");
  CHECK(message("-5") == "'' in '-5' is not a UAV id 1..100000");
  CHECK(message("100001") == "'100001' in '100001' is not a UAV id 1..100000");
}

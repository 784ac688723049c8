// URDF limits: a document nested deeper than max_urdf_depth, or larger than max_urdf_bytes, is a
// ModelError naming the source and the limit, found before TinyXML recurses into it.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include "test_models.hpp"

using namespace belay::rbd;
using Catch::Matchers::Contains;

TEST_CASE("urdf limits: nesting depth of XML texts", "[rbd][urdf][limits]") {
  CHECK(xml_nesting_depth("<robot/>") == 0);
  CHECK(xml_nesting_depth("<robot><link name=\"a\"/></robot>") == 1);
  CHECK(xml_nesting_depth("<?xml version=\"1.0\"?><a><b><c></c></b></a>") == 3);
  // Comments, CDATA, declarations and '>' inside attribute values are not elements.
  CHECK(xml_nesting_depth("<!DOCTYPE x><a><!-- <b><c><d> --><![CDATA[<e><f>]]></a>") == 1);
  CHECK(xml_nesting_depth("<a x=\"1>2\" y='<b>'><c/></a>") == 1);
  // Unclosed elements count as they go, and counting stops past the limit.
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "<link name=\"base_link\">\n";
  CHECK(xml_nesting_depth(deep, 64) == 65);
}

TEST_CASE("urdf limits: the rope-biped URDF is well within the limit", "[rbd][urdf][limits]") {
  std::ifstream is(BELAY_ROPE_BIPED_URDF);
  const std::string xml((std::istreambuf_iterator<char>(is)), {});
  const int depth = xml_nesting_depth(xml);
  CHECK(depth >= 4);
  CHECK(depth <= 8);
}

TEST_CASE("urdf limits: a deeply nested URDF is refused, not a stack overflow",
          "[rbd][urdf][limits]") {
  // The file: the rope-biped's <link name="base_link"> repeated (there 10^6 times).
  std::string deep = "<robot name=\"r\">\n";
  for (int i = 0; i < 200000; ++i) deep += "<link name=\"base_link\">\n";
  CHECK_THROWS_AS(build_model_from_urdf_string(deep, {}, "deep.urdf"), ModelError);
  CHECK_THROWS_WITH(build_model_from_urdf_string(deep, {}, "deep.urdf"),
                    Contains("deep.urdf") && Contains("nested deeper than 64 levels"));
}

TEST_CASE("urdf limits: a file larger than the limit is refused unread", "[rbd][urdf][limits]") {
  std::random_device rd;
  const auto p =
      std::filesystem::temp_directory_path() / ("belay_big_" + std::to_string(rd()) + ".urdf");
  {
    std::ofstream os(p);
    const std::string comment = "<!--" + std::string(4096, 'x') + "-->\n";
    for (std::size_t n = 0; n <= max_urdf_bytes / comment.size(); ++n) os << comment;
  }
  CHECK_THROWS_WITH(build_model_from_urdf_file(p.string()),
                    Contains(p.string()) && Contains("more than the limit for a URDF"));
  std::filesystem::remove(p);
}

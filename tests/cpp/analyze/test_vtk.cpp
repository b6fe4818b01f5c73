#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <stdexcept>

#include "analyze/vtk.hpp"

namespace polyshear::analyze::vtk {
namespace {

// a tetrahedron (4 points, 4 triangles), a sphere centre as a vertex and one line
PolyData small_scene() {
  PolyData data;
  data.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(2, 2, 2)};
  data.vertices = {4};
  data.lines = {{0, 4}};
  data.polygons = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  data.point_data.push_back({"radius", 1, {0, 0, 0, 0, 0.5}, false});
  data.cell_data.push_back({"particle", 1, {1, -1, 0, 0, 0, 0}, true});
  data.cell_data.push_back({"fn", 1, {0.1234567890123456789, 2.5, NAN, 0, 0, 0}, false});
  return data;
}

std::string attribute(const std::string& text, const std::string& name) {
  const std::regex pattern(name + "=\"([^\"]*)\"");
  std::smatch match;
  if (!std::regex_search(text, match, pattern)) return "";
  return match[1];
}

// the whitespace-separated values of the DataArray named `name` in the element `tag`
std::vector<std::string> array_values(const std::string& text, const std::string& tag, const std::string& name) {
  const auto section = text.find("<" + tag + ">");
  const auto at = text.find("Name=\"" + name + "\"", section);
  const auto start = text.find('>', at) + 1;
  const auto end = text.find("</DataArray>", start);
  std::istringstream values(text.substr(start, end - start));
  std::vector<std::string> out;
  for (std::string value; values >> value;) out.push_back(value);
  return out;
}

TEST(Vtk, PolyDataCountsAndArraysReadBack) {
  const std::string text = polydata_file(small_scene(), Encoding::ascii);
  EXPECT_EQ(attribute(text, "NumberOfPoints"), "5");
  EXPECT_EQ(attribute(text, "NumberOfVerts"), "1");
  EXPECT_EQ(attribute(text, "NumberOfLines"), "1");
  EXPECT_EQ(attribute(text, "NumberOfPolys"), "4");
  EXPECT_EQ(array_values(text, "Points", "Points").size(), 15U);
  EXPECT_EQ(array_values(text, "Polys", "connectivity").size(), 12U);
  EXPECT_EQ(array_values(text, "Polys", "offsets"), (std::vector<std::string>{"3", "6", "9", "12"}));
  EXPECT_EQ(array_values(text, "Lines", "connectivity"), (std::vector<std::string>{"0", "4"}));
  EXPECT_EQ(array_values(text, "Verts", "connectivity"), (std::vector<std::string>{"4"}));
  const auto particle = array_values(text, "CellData", "particle");
  EXPECT_EQ(particle, (std::vector<std::string>{"1", "-1", "0", "0", "0", "0"}));
  const auto fn = array_values(text, "CellData", "fn");
  ASSERT_EQ(fn.size(), 6U);
  EXPECT_EQ(std::stod(fn[0]), 0.1234567890123456789);  // 17 digits: the same double back
  EXPECT_EQ(fn[2], "nan");
  EXPECT_EQ(array_values(text, "PointData", "radius").back(), "0.5");
}

TEST(Vtk, ArraysOfTheWrongLengthAndBadCellsAreRefused) {
  PolyData data = small_scene();
  data.cell_data[0].values.pop_back();
  EXPECT_THROW(polydata_file(data), std::invalid_argument);
  data = small_scene();
  data.lines.push_back({0, 5});
  EXPECT_THROW(polydata_file(data), std::invalid_argument);
  data = small_scene();
  data.polygons.push_back({0, 1});
  EXPECT_THROW(polydata_file(data), std::invalid_argument);
  data = small_scene();
  data.point_data[0].components = 3;
  EXPECT_THROW(polydata_file(data), std::invalid_argument);
}

TEST(Vtk, CollectionListsEveryEntry) {
  const std::string text = collection_xml({{0.0, "particles_000.vtp", 0}, {0.5, "particles_001.vtp", 0}});
  EXPECT_NE(text.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("timestep=\"0.5\" group=\"\" part=\"0\" file=\"particles_001.vtp\""), std::string::npos);
  std::size_t count = 0;
  for (auto at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1)) ++count;
  EXPECT_EQ(count, 2U);
  EXPECT_THROW(collection_xml({{0.0, "a\"b.vtp", 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace polyshear::analyze::vtk

#include "analyze/vtk.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace polyshear::analyze::vtk {
namespace {

void put_number(std::ostringstream& out, double value, bool integer) {
  if (std::isnan(value)) {
    out << "nan";
  } else if (std::isinf(value)) {
    out << (value > 0 ? "inf" : "-inf");
  } else if (integer) {
    out << static_cast<long long>(value);
  } else {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    out << buffer;
  }
}

void put_array(std::ostringstream& out, const DataArray& array) {
  out << "        <DataArray type=\"" << (array.integer ? "Int64" : "Float64") << "\" Name=\"" << array.name << '"';
  if (array.components != 1) out << " NumberOfComponents=\"" << array.components << '"';
  out << " format=\"ascii\">\n         ";
  for (std::size_t k = 0; k < array.values.size(); ++k) {
    out << ' ';
    put_number(out, array.values[k], array.integer);
  }
  out << "\n        </DataArray>\n";
}

void put_indices(std::ostringstream& out, const char* name, const std::vector<long long>& values) {
  out << "        <DataArray type=\"Int64\" Name=\"" << name << "\" format=\"ascii\">\n         ";
  for (const long long value : values) out << ' ' << value;
  out << "\n        </DataArray>\n";
}

void put_cells(std::ostringstream& out, const char* tag, const std::vector<std::vector<int>>& cells) {
  std::vector<long long> connectivity, offsets;
  long long end = 0;
  for (const auto& cell : cells) {
    for (const int point : cell) connectivity.push_back(point);
    end += static_cast<long long>(cell.size());
    offsets.push_back(end);
  }
  out << "      <" << tag << ">\n";
  put_indices(out, "connectivity", connectivity);
  put_indices(out, "offsets", offsets);
  out << "      </" << tag << ">\n";
}

void check_array(const DataArray& array, std::size_t tuples, const char* where) {
  if (array.name.empty() || array.name.find_first_of("\"<>&") != std::string::npos)
    throw std::invalid_argument(std::string("vtk: ") + where + " array with an empty or unquotable name");
  if (array.components < 1)
    throw std::invalid_argument("vtk: " + std::string(where) + " array '" + array.name + "' has no components");
  if (array.values.size() != tuples * static_cast<std::size_t>(array.components))
    throw std::invalid_argument("vtk: " + std::string(where) + " array '" + array.name + "' has " +
                                std::to_string(array.values.size()) + " values, expected " +
                                std::to_string(tuples * static_cast<std::size_t>(array.components)));
}

}  // namespace

void PolyData::validate() const {
  const auto count = static_cast<long long>(points.size());
  const auto check_point = [count](long long index, const std::string& cell) {
    if (index < 0 || index >= count)
      throw std::invalid_argument("vtk: " + cell + " refers to point " + std::to_string(index) + " of " +
                                  std::to_string(count));
  };
  for (std::size_t c = 0; c < vertices.size(); ++c) check_point(vertices[c], "vertex " + std::to_string(c));
  for (std::size_t c = 0; c < lines.size(); ++c)
    for (const int p : lines[c]) check_point(p, "line " + std::to_string(c));
  for (std::size_t c = 0; c < polygons.size(); ++c) {
    if (polygons[c].size() < 3) throw std::invalid_argument("vtk: polygon " + std::to_string(c) + " has < 3 points");
    for (const int p : polygons[c]) check_point(p, "polygon " + std::to_string(c));
  }
  for (const auto& array : point_data) check_array(array, points.size(), "point");
  for (const auto& array : cell_data) check_array(array, cell_count(), "cell");
}

std::string polydata_xml(const PolyData& data) {
  data.validate();
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << data.points.size() << "\" NumberOfVerts=\"" << data.vertices.size()
      << "\" NumberOfLines=\"" << data.lines.size() << "\" NumberOfStrips=\"0\" NumberOfPolys=\""
      << data.polygons.size() << "\">\n";
  out << "      <PointData>\n";
  for (const auto& array : data.point_data) put_array(out, array);
  out << "      </PointData>\n      <CellData>\n";
  for (const auto& array : data.cell_data) put_array(out, array);
  out << "      </CellData>\n      <Points>\n";
  DataArray points{"Points", 3, {}, false};
  for (const Vec3& p : data.points) points.values.insert(points.values.end(), {p.x(), p.y(), p.z()});
  put_array(out, points);
  out << "      </Points>\n";
  std::vector<std::vector<int>> cells;
  for (const int v : data.vertices) cells.push_back({v});
  put_cells(out, "Verts", cells);
  cells.clear();
  for (const auto& line : data.lines) cells.push_back({line[0], line[1]});
  put_cells(out, "Lines", cells);
  put_cells(out, "Strips", {});
  put_cells(out, "Polys", data.polygons);
  out << "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out.str();
}

std::string collection_xml(const std::vector<CollectionEntry>& entries) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (const auto& entry : entries) {
    if (entry.file.find_first_of("\"<>&") != std::string::npos)
      throw std::invalid_argument("vtk: unquotable file name '" + entry.file + "'");
    out << "    <DataSet timestep=\"";
    put_number(out, entry.time, false);
    out << "\" group=\"\" part=\"" << entry.part << "\" file=\"" << entry.file << "\"/>\n";
  }
  out << "  </Collection>\n</VTKFile>\n";
  return out.str();
}

}  // namespace polyshear::analyze::vtk

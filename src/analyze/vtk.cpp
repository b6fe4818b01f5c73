#include "analyze/vtk.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// One array's bytes for the appended section: VTK's compressed layout with UInt64
// headers, [blocks, block size, last block's size, compressed size of each block]
// then the compressed blocks.
std::string compressed_block_data(const std::string& raw) {
  constexpr std::size_t block = 1 << 15;
  const std::size_t blocks = raw.empty() ? 0 : (raw.size() + block - 1) / block;
  std::vector<std::uint64_t> header{blocks, block, raw.empty() ? 0 : raw.size() - (blocks - 1) * block};
  std::string data;
  for (std::size_t k = 0; k < blocks; ++k) {
    const std::size_t size = std::min(block, raw.size() - k * block);
    uLongf packed_size = compressBound(uLong(size));
    std::string packed(packed_size, '\0');
    if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                  reinterpret_cast<const Bytef*>(raw.data() + k * block), uLong(size), Z_DEFAULT_COMPRESSION) != Z_OK)
      throw std::runtime_error("vtk: zlib could not compress an array");
    header.push_back(packed_size);
    data.append(packed.data(), packed_size);
  }
  std::string bytes(reinterpret_cast<const char*>(header.data()), header.size() * sizeof(std::uint64_t));
  return bytes + data;
}

// Writes the XML of the arrays; in the compressed encoding their data go to the
// appended section, each tag naming its offset there.
class ArrayWriter {
 public:
  ArrayWriter(std::ostringstream& out, Encoding encoding) : out_(out), encoding_(encoding) {}

  void put(const std::string& name, int components, const std::vector<double>& values, bool integer) {
    out_ << "        <DataArray type=\"" << (integer ? "Int64" : "Float64") << "\" Name=\"" << name << '"';
    if (components != 1) out_ << " NumberOfComponents=\"" << components << '"';
    if (encoding_ == Encoding::compressed) {
      out_ << " format=\"appended\" offset=\"" << appended_.size() << "\"/>\n";
      appended_ += compressed_block_data(integer ? bytes_of_integers(values) : bytes_of(values));
      return;
    }
    out_ << " format=\"ascii\">\n         ";
    for (const double value : values) {
      out_ << ' ';
      put_number(out_, value, integer);
    }
    out_ << "\n        </DataArray>\n";
  }
  void put(const DataArray& array) { put(array.name, array.components, array.values, array.integer); }

  // the raw appended section, to follow the XML's closing </PolyData>
  const std::string& appended() const { return appended_; }

 private:
  static std::string bytes_of(const std::vector<double>& values) {
    return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
  }
  static std::string bytes_of_integers(const std::vector<double>& values) {
    std::vector<std::int64_t> whole(values.begin(), values.end());
    return std::string(reinterpret_cast<const char*>(whole.data()), whole.size() * sizeof(std::int64_t));
  }

  std::ostringstream& out_;
  Encoding encoding_;
  std::string appended_;
};

void put_cells(ArrayWriter& writer, std::ostringstream& out, const char* tag, const std::vector<std::vector<int>>& cells) {
  std::vector<double> connectivity, offsets;
  double end = 0;
  for (const auto& cell : cells) {
    for (const int point : cell) connectivity.push_back(point);
    end += double(cell.size());
    offsets.push_back(end);
  }
  out << "      <" << tag << ">\n";
  writer.put("connectivity", 1, connectivity, true);
  writer.put("offsets", 1, offsets, true);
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

std::string polydata_file(const PolyData& data, Encoding encoding) {
  data.validate();
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\""
      << (encoding == Encoding::compressed ? " compressor=\"vtkZLibDataCompressor\"" : "") << ">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << data.points.size() << "\" NumberOfVerts=\"" << data.vertices.size()
      << "\" NumberOfLines=\"" << data.lines.size() << "\" NumberOfStrips=\"0\" NumberOfPolys=\""
      << data.polygons.size() << "\">\n";
  ArrayWriter writer(out, encoding);
  out << "      <PointData>\n";
  for (const auto& array : data.point_data) writer.put(array);
  out << "      </PointData>\n      <CellData>\n";
  for (const auto& array : data.cell_data) writer.put(array);
  out << "      </CellData>\n      <Points>\n";
  std::vector<double> points;
  for (const Vec3& p : data.points) points.insert(points.end(), {p.x(), p.y(), p.z()});
  writer.put("Points", 3, points, false);
  out << "      </Points>\n";
  std::vector<std::vector<int>> cells;
  for (const int v : data.vertices) cells.push_back({v});
  put_cells(writer, out, "Verts", cells);
  cells.clear();
  for (const auto& line : data.lines) cells.push_back({line[0], line[1]});
  put_cells(writer, out, "Lines", cells);
  put_cells(writer, out, "Strips", {});
  put_cells(writer, out, "Polys", data.polygons);
  out << "    </Piece>\n  </PolyData>\n";
  // the appended section is raw bytes after an underscore
  if (encoding == Encoding::compressed) out << "  <AppendedData encoding=\"raw\">\n   _" << writer.appended() << "\n  </AppendedData>\n";
  out << "</VTKFile>\n";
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

#pragma once
// ParaView files from plain arrays: VTK XML PolyData (.vtp) and the .pvd collection
// that indexes them by time. No engine, no HDF5: the command that reads a packing or
// shear file (src/apps/vtk_command.cpp) fills a PolyData and writes the file.
//
// A .vtp piece holds points and up to three kinds of cells, stored in VTK's order:
// vertices (one point each), lines (two points), polygons (any number of points).
// Cell arrays give one value per cell in that order (vertices, then lines, then
// polygons); point arrays one value (or one tuple of `components`) per point.
// Two encodings. ascii: doubles with 17 significant digits, so a file read back gives
// the same numbers; NaN and infinities as VTK's readers expect (nan, inf, -inf).
// compressed (the default): every array as little-endian Float64 or Int64 bytes,
// zlib-compressed in blocks, in one raw <AppendedData> section after the XML (VTK's
// "appended" format with vtkZLibDataCompressor and UInt64 headers): the same numbers
// bit for bit, a fraction of the size, read by ParaView and VTK's own reader alike.
#include <array>
#include <string>
#include <vector>

#include "math/types.hpp"

namespace polyshear::analyze::vtk {

struct DataArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  // (count × components) row-major
  bool integer = false;        // written as Int64 (values must be whole numbers)
};

struct PolyData {
  std::vector<Vec3> points;
  std::vector<int> vertices;                 // one point index per vertex cell
  std::vector<std::array<int, 2>> lines;     // two point indices per line cell
  std::vector<std::vector<int>> polygons;    // point indices, counter-clockwise seen from outside
  std::vector<DataArray> point_data;         // each: points.size() tuples
  std::vector<DataArray> cell_data;          // each: vertices + lines + polygons tuples

  std::size_t cell_count() const { return vertices.size() + lines.size() + polygons.size(); }

  // throws std::invalid_argument naming the array or cell that does not fit
  void validate() const;
};

enum class Encoding { ascii, compressed };

// the .vtp file of one piece (text, or XML followed by the appended binary section)
std::string polydata_file(const PolyData& data, Encoding encoding = Encoding::compressed);

struct CollectionEntry {
  double time = 0;
  std::string file;  // relative to the .pvd
  int part = 0;
};

// the .pvd text listing the entries (ParaView's time-series index)
std::string collection_xml(const std::vector<CollectionEntry>& entries);

}  // namespace polyshear::analyze::vtk

#pragma once
// A thin RAII layer over the HDF5 C API: files written atomically with object time
// tracking off (same content, same bytes), files read with one-line errors.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace polyshear::h5 {

// Every failure of this layer: the message names the file and what is wrong.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  ~Handle();
  hid_t id() const { return id_; }
  void close();

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// A group (or the file's root group) to read from or write into.
class Group {
 public:
  Group(hid_t id, std::string path, std::string file) : id_(id), path_(std::move(path)), file_(std::move(file)) {}
  hid_t id() const { return id_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  Group create_group(const std::string& name) const;
  Group open_group(const std::string& name) const;
  bool has(const std::string& name) const;
  bool has_attribute(const std::string& name) const;

  // datasets: row-major, `shape` gives the extent of each dimension
  void write(const std::string& name, const std::vector<double>& data, const std::vector<hsize_t>& shape) const;
  void write(const std::string& name, const std::vector<std::int64_t>& data, const std::vector<hsize_t>& shape) const;
  void write(const std::string& name, const std::vector<std::int32_t>& data, const std::vector<hsize_t>& shape) const;
  std::vector<double> read_doubles(const std::string& name, std::vector<hsize_t>* shape = nullptr) const;
  std::vector<std::int64_t> read_int64(const std::string& name, std::vector<hsize_t>* shape = nullptr) const;
  std::vector<std::int32_t> read_int32(const std::string& name, std::vector<hsize_t>* shape = nullptr) const;

  void set_attribute(const std::string& name, const std::string& value) const;
  void set_attribute(const std::string& name, double value) const;
  void set_attribute(const std::string& name, std::int64_t value) const;
  std::string string_attribute(const std::string& name) const;
  double double_attribute(const std::string& name) const;
  std::int64_t int_attribute(const std::string& name) const;

  // "FILE:/group/name" for messages
  std::string where(const std::string& name) const;

 private:
  Handle owned_;
  hid_t id_;
  std::string path_;
  std::string file_;
  friend class File;
  Group(Handle owned, std::string path, std::string file);
  template <class T>
  void write_typed(const std::string& name, const std::vector<T>& data, const std::vector<hsize_t>& shape,
                   hid_t file_type, hid_t memory_type) const;
  template <class T>
  std::vector<T> read_typed(const std::string& name, std::vector<hsize_t>* shape, hid_t memory_type) const;
};

// A polyshear HDF5 file. Written files go to a temporary name beside the target and
// are renamed onto it by commit(); a file never committed is removed, so readers
// never see half a file. Every file carries the root attribute `polyshear_kind`.
class File {
 public:
  static File create(const std::filesystem::path& path, const std::string& kind);
  // Opens for reading and checks the kind; throws Error naming the file otherwise.
  static File open(const std::filesystem::path& path, const std::string& expected_kind);
  // Opens any polyshear file, whatever its kind.
  static File open_any(const std::filesystem::path& path);
  // Opens an HDF5 file written by another program (no kind attribute expected).
  static File open_foreign(const std::filesystem::path& path);

  File(File&& other) noexcept;
  File& operator=(File&& other) = delete;
  ~File();

  Group root() const { return Group(handle_.id(), "/", path_.string()); }
  std::string kind() const;
  const std::filesystem::path& path() const { return path_; }
  void commit();

 private:
  File(Handle handle, std::filesystem::path path, std::filesystem::path temporary);
  Handle handle_;
  std::filesystem::path path_;
  std::filesystem::path temporary_;  // empty when reading or committed
};

// Writes text to `path` through a temporary file and a rename.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

// The linked HDF5 library's version, "1.10.8".
std::string library_version();

}  // namespace polyshear::h5

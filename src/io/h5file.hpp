#pragma once
// HDF5 files that netCDF-4 readers (netCDF-C, h5netcdf, xarray) open as they are: every dataset has a
// dimension scale on each axis, and every dataset carries `units` (a symbol: "s", "rad", "1", never
// "... since ...") and `long_name`. The writer builds the file under a temporary name and renames it
// on commit, so a half-written file never appears under the requested name. Conventions:
// docs/hdf5-schema.md.
//
// Object paths: groups are "a" or "/a/b" ("" or "/" is the root); a scale named without '/' lives in
// the same group as the dataset that uses it, one starting with '/' is an absolute path.
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "lvsim/io/errors.hpp"  // OutputError

namespace lvsim {

// Element types of appendable datasets (stored little-endian).
enum class H5Numeric { Float64, Int8, Int32, Int64 };

// The integer element types; their overloads are templates so that a braced list of numbers,
// {0.0, 0.1}, always selects the float64 overload.
template <class T>
using IfH5Int = std::enable_if_t<std::is_same_v<T, std::int8_t> || std::is_same_v<T, std::int32_t> ||
                                     std::is_same_v<T, std::int64_t>,
                                 int>;

class H5Writer {
 public:
  // 4096 float64 records = 32 KiB, inside the 10 KiB - 1 MiB chunk range h5py recommends.
  static constexpr std::size_t kDefaultChunk = 4096;

  // Creates `<path>.tmp.<pid>`; throws OutputError if the directory is missing or not writable.
  explicit H5Writer(const std::string& path);
  // Without commit() the temporary file is closed and removed.
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  // Checks that every dataset is as long as its scales, flushes, closes, fsyncs and renames the
  // temporary file to path(). Afterwards the writer accepts no more calls.
  void commit();
  const std::string& path() const { return m_path; }
  const std::string& tempPath() const { return m_tmp; }

  // Creates the group and missing parents; an existing group is left as it is. Every write below
  // creates its group the same way.
  void group(const std::string& name);

  // 1-D coordinate dataset made a dimension scale named `name`.
  void writeScale(const std::string& group, const std::string& name, const std::vector<double>& values,
                  const std::string& units, const std::string& long_name);
  template <class Int, IfH5Int<Int> = 0>
  void writeScale(const std::string& group, const std::string& name, const std::vector<Int>& values,
                  const std::string& units, const std::string& long_name) {
    writeScaleImpl(group, name, values, units, long_name);
  }

  // 1-D dataset over scale `scale` (same length), which must already exist.
  void writeSeries(const std::string& group, const std::string& name, const std::string& scale,
                   const std::vector<double>& data, const std::string& units, const std::string& long_name);
  template <class Int, IfH5Int<Int> = 0>
  void writeSeries(const std::string& group, const std::string& name, const std::string& scale,
                   const std::vector<Int>& data, const std::string& units, const std::string& long_name) {
    writeSeriesImpl(group, name, scale, data.data(), data.size(), units, long_name);
  }
  // The same from n contiguous values (a column of a run record, without copying it out).
  void writeSeries(const std::string& group, const std::string& name, const std::string& scale, const double* data,
                   std::size_t n, const std::string& units, const std::string& long_name);

  // 2-D float64 dataset [scales[0], scales[1]]; data is row-major with rows x cols = the scales'
  // lengths.
  void write2D(const std::string& group, const std::string& name, const std::array<std::string, 2>& scales,
               const std::vector<double>& data, const std::string& units, const std::string& long_name);

  // Chunked datasets of unlimited length, empty at first, grown by appendSeries. A scale and its
  // series must have been appended to the same length by commit().
  void createAppendableScale(const std::string& group, const std::string& name, H5Numeric type,
                             const std::string& units, const std::string& long_name,
                             std::size_t chunk = kDefaultChunk);
  void createAppendableSeries(const std::string& group, const std::string& name, const std::string& scale,
                              H5Numeric type, const std::string& units, const std::string& long_name,
                              std::size_t chunk = kDefaultChunk);
  // Appends to an appendable scale or series; the element type must be the one it was created with.
  void appendSeries(const std::string& group, const std::string& name, const std::vector<double>& data);
  template <class Int, IfH5Int<Int> = 0>
  void appendSeries(const std::string& group, const std::string& name, const std::vector<Int>& data) {
    appendImpl(group, name, data);
  }

  // A scalar variable-length UTF-8 string dataset (units "1"): text of any size (an attribute
  // must fit the 64 KiB object header).
  void writeText(const std::string& group, const std::string& name, const std::string& text,
                 const std::string& long_name);

  // Attributes on a group or dataset ("/" = file root); an existing attribute is replaced. Strings
  // are fixed-length, NUL-terminated UTF-8 (read as text by h5py, h5netcdf and netCDF-C).
  void setStringAttr(const std::string& object, const std::string& name, const std::string& value);
  void setDoubleAttr(const std::string& object, const std::string& name, double value);
  void setIntAttr(const std::string& object, const std::string& name, std::int64_t value);
  void setDoubleArrayAttr(const std::string& object, const std::string& name,
                          const std::vector<double>& values);
  // For CF flag_values, which must have the type of their int8 variable.
  void setInt8ArrayAttr(const std::string& object, const std::string& name,
                        const std::vector<std::int8_t>& values);
  void setInt32ArrayAttr(const std::string& object, const std::string& name,
                         const std::vector<std::int32_t>& values);

 private:
  struct Attachment {
    std::string dataset, scale;
    unsigned dim;
    std::uint64_t dataset_ref;  // HDF5 object reference to the dataset (its REFERENCE_LIST entry)
  };
  struct OpenScale {
    std::int64_t id;
    std::uint64_t ref;  // object reference to the scale (DIMENSION_LIST entries)
  };
  std::int64_t file() const;  // the open file id; throws once committed
  template <class T>
  void writeScaleImpl(const std::string& group, const std::string& name, const std::vector<T>& values,
                      const std::string& units, const std::string& long_name);
  template <class T>
  void writeSeriesImpl(const std::string& group, const std::string& name, const std::string& scale, const T* data,
                       std::size_t n, const std::string& units, const std::string& long_name);
  template <class T>
  void appendImpl(const std::string& group, const std::string& name, const std::vector<T>& data);
  template <class T>
  void setArrayAttrImpl(const std::string& object, const std::string& name, const std::vector<T>& values);
  // What the writer made is remembered, so that a write does not look it up in the file again
  // (each lookup walks the group's link index): the groups, and each dataset's extent.
  struct Created {
    std::vector<std::uint64_t> dims;
    bool scale;
  };
  void ensureGroup(const std::string& group);
  void created(const std::string& dataset, std::vector<std::uint64_t> dims, bool scale);
  std::uint64_t scaleLength(const std::string& scale) const;
  void attach(std::int64_t dataset_id, const std::string& dataset, const std::vector<std::string>& scales);
  void writeReferenceLists();
  void closeScales();
  void checkAttachedLengths() const;

  std::string m_path, m_tmp;
  std::int64_t m_file = -1;
  bool m_committed = false;
  std::vector<Attachment> m_attachments;
  std::set<std::string> m_groups;
  std::map<std::string, Created> m_created;
  std::map<std::string, OpenScale> m_scales;  // scales kept open for attach() and commit; closed before the file
};

// Provenance of an output file: root attributes, except the texts of the input files
// ("input_text", "input_text_2", ...), which become root text datasets of the same names.
void writeProvenance(H5Writer& w, const std::map<std::string, std::string>& prov);

struct H5Matrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;  // row-major
};

// Read-only access. Errors are InputError(file, object path, 0, what).
class H5Reader {
 public:
  explicit H5Reader(const std::string& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;
  const std::string& path() const { return m_path; }

  // Names (not paths) of the groups / datasets directly in `group`, in alphabetical order.
  std::vector<std::string> groups(const std::string& group = "/") const;
  std::vector<std::string> datasets(const std::string& group = "/") const;
  bool exists(const std::string& object) const;

  // Any integer or float 1-D dataset, converted to double.
  std::vector<double> readSeries(const std::string& dataset) const;
  // An integer 1-D dataset, converted to int64 (exact for every type the writer stores).
  std::vector<std::int64_t> readIntSeries(const std::string& dataset) const;
  // A 2-D numeric dataset, converted to double.
  H5Matrix read2D(const std::string& dataset) const;
  // NAME of the dimension scale attached to axis `dim`.
  std::string scaleName(const std::string& dataset, unsigned dim) const;

  bool hasAttr(const std::string& object, const std::string& name) const;
  std::string stringAttr(const std::string& object, const std::string& name) const;  // fixed or vlen
  double doubleAttr(const std::string& object, const std::string& name) const;
  std::int64_t intAttr(const std::string& object, const std::string& name) const;
  std::vector<double> doubleArrayAttr(const std::string& object, const std::string& name) const;
  std::vector<std::int64_t> intArrayAttr(const std::string& object, const std::string& name) const;

 private:
  std::string m_path;
  std::int64_t m_file = -1;
};

}  // namespace lvsim

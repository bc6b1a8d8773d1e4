#include "lvsim/io/h5file.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/output_file.hpp"

namespace lvsim {

static_assert(std::is_same_v<hid_t, std::int64_t>, "h5file.hpp stores hid_t as std::int64_t");

// HDF5's own exit handler closes every file still open, and crashes (H5F__close_cb) on a file
// whose close already failed on a full disk. Every file is closed explicitly here (the writer's
// commit or destructor, the reader's destructor), so the handler is never needed: it is switched
// off before the library initialises (static initialisation, before main).
const herr_t kNoHdf5Atexit = H5dont_atexit();

namespace {

// Owns one HDF5 identifier.
class Hid {
 public:
  using Close = herr_t (*)(hid_t);
  Hid(hid_t id, Close close) : m_id(id), m_close(close) {}
  Hid(Hid&& o) noexcept : m_id(o.m_id), m_close(o.m_close) { o.m_id = -1; }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid& operator=(Hid&&) = delete;
  ~Hid() {
    if (m_id >= 0) m_close(m_id);
  }
  hid_t get() const { return m_id; }
  bool ok() const { return m_id >= 0; }

 private:
  hid_t m_id;
  Close m_close;
};

// The innermost message on the HDF5 error stack (for system calls it quotes errno), then clears it.
std::string hdf5Detail() {
  std::string msg;
  auto innermost = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    auto* s = static_cast<std::string*>(out);
    if (s->empty() && e->desc != nullptr) *s = e->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &msg);
  H5Eclear2(H5E_DEFAULT);
  // A file-driver message quotes time, buffer and sizes over two lines: keep its strerror text.
  const std::string key = "error message = '";
  const auto b = msg.find(key), e = b == std::string::npos ? b : msg.find('\'', b + key.size());
  if (e != std::string::npos) msg = msg.substr(b + key.size(), e - b - key.size());
  return msg.empty() ? std::string() : " (HDF5: " + msg + ")";
}

// The strerror text of a file-driver failure, from hdf5Detail()'s " (HDF5: TEXT)".
std::string systemError(const std::string& detail) {
  const std::string pre = " (HDF5: ";
  if (detail.size() > pre.size() + 1 && detail.compare(0, pre.size(), pre) == 0)
    return detail.substr(pre.size(), detail.size() - pre.size() - 1);
  return "directory missing or not writable" + detail;
}

[[noreturn]] void writeFail(const std::string& file, const std::string& object, const std::string& what) {
  throw OutputError(file, object, what + hdf5Detail());
}

[[noreturn]] void readFail(const std::string& file, const std::string& object, const std::string& what) {
  throw InputError(file, object, 0, what + hdf5Detail());
}

// ---- names and paths --------------------------------------------------------------------------

// "a//b/", "/a/b" -> "/a/b"; "" and "/" -> "/".
std::string absPath(const std::string& p) {
  std::string out;
  for (std::size_t b = 0; b < p.size();) {
    const std::size_t e = std::min(p.find('/', b), p.size());
    if (e > b) out += "/" + p.substr(b, e - b);
    b = e + 1;
  }
  return out.empty() ? "/" : out;
}

std::string join(const std::string& group, const std::string& name) {
  return group == "/" ? "/" + name : group + "/" + name;
}

std::string scalePath(const std::string& group, const std::string& scale) {
  return !scale.empty() && scale.front() == '/' ? scale : join(group, scale);
}

void checkName(const std::string& file, const std::string& group, const std::string& name) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos)
    throw OutputError(file, group, "invalid dataset name '" + name + "' (empty, '.' or contains '/')");
}

// xarray decodes "seconds", "days", ... to timedelta64 and "X since T" to datetime64; lvsim data
// stay float64, so time is "s" and such units are refused.
void checkDescription(const std::string& file, const std::string& object, const std::string& units,
                      const std::string& long_name) {
  static const char* const timeWords[] = {
      "day",     "days",        "hour",         "hours",       "minute",       "minutes",    "second",
      "seconds", "millisecond", "milliseconds", "microsecond", "microseconds", "nanosecond", "nanoseconds"};
  if (units.empty()) throw OutputError(file, object, "units must not be empty (\"1\" if dimensionless)");
  if (long_name.empty()) throw OutputError(file, object, "long_name must not be empty");
  const bool timeWord = std::find(std::begin(timeWords), std::end(timeWords), units) != std::end(timeWords);
  if (timeWord || units.find("since") != std::string::npos)
    throw OutputError(file, object, "units '" + units + "' would be decoded as a time type; use \"s\"");
}

// ---- element types ----------------------------------------------------------------------------

template <class T>
struct H5Type;
template <>
struct H5Type<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t stored() { return H5T_IEEE_F64LE; }
};
template <>
struct H5Type<std::int8_t> {
  static hid_t mem() { return H5T_NATIVE_INT8; }
  static hid_t stored() { return H5T_STD_I8LE; }
};
template <>
struct H5Type<std::int32_t> {
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static hid_t stored() { return H5T_STD_I32LE; }
};
template <>
struct H5Type<std::int64_t> {
  static hid_t mem() { return H5T_NATIVE_INT64; }
  static hid_t stored() { return H5T_STD_I64LE; }
};

hid_t storedType(H5Numeric t) {
  switch (t) {
    case H5Numeric::Float64:
      return H5T_IEEE_F64LE;
    case H5Numeric::Int8:
      return H5T_STD_I8LE;
    case H5Numeric::Int32:
      return H5T_STD_I32LE;
    case H5Numeric::Int64:
      return H5T_STD_I64LE;
  }
  throw std::logic_error("unknown H5Numeric");
}

// ---- writer helpers ---------------------------------------------------------------------------

// Link creation order is tracked, as netCDF-C does, so readers list variables in the order written.
Hid orderedGroupPlist(const std::string& file) {
  Hid gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  if (!gcpl.ok() || H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0)
    writeFail(file, "", "cannot set up group creation properties");
  return gcpl;
}

// `group` is an absPath().
void ensureGroupIn(hid_t f, const std::string& file, const std::string& group) {
  std::string cur;
  std::size_t b = 1;
  while (b < group.size()) {
    const std::size_t e = std::min(group.find('/', b), group.size());
    cur += "/" + group.substr(b, e - b);
    b = e + 1;
    const htri_t there = H5Lexists(f, cur.c_str(), H5P_DEFAULT);
    if (there < 0) writeFail(file, cur, "cannot look up group");
    if (there == 0) {
      Hid gcpl = orderedGroupPlist(file);
      Hid g(H5Gcreate2(f, cur.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
      if (!g.ok()) writeFail(file, cur, "cannot create group");
      continue;
    }
    Hid o(H5Oopen(f, cur.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o.ok() || H5Iget_type(o.get()) != H5I_GROUP) writeFail(file, cur, "exists and is not a group");
  }
}

Hid openObject(hid_t f, const std::string& file, const std::string& path) {
  Hid o(H5Oopen(f, path.c_str(), H5P_DEFAULT), H5Oclose);
  if (!o.ok()) writeFail(file, path, "no such group or dataset");
  return o;
}

// A new dataset of `dims`; chunk > 0 makes it extendable along axis 0 (1-D only).
Hid createDataset(hid_t f, const std::string& file, const std::string& path, hid_t type,
                  const std::vector<hsize_t>& dims, std::size_t chunk) {
  const htri_t there = H5Lexists(f, path.c_str(), H5P_DEFAULT);
  if (there != 0) writeFail(file, path, there > 0 ? "already exists" : "cannot look up dataset");
  const hsize_t unlimited = H5S_UNLIMITED;
  Hid space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), chunk > 0 ? &unlimited : nullptr),
            H5Sclose);
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  const hsize_t c = chunk;
  if (!space.ok() || !dcpl.ok() || (chunk > 0 && H5Pset_chunk(dcpl.get(), 1, &c) < 0))
    writeFail(file, path, "cannot set up dataset creation properties");
  Hid d(H5Dcreate2(f, path.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) writeFail(file, path, "cannot create dataset");
  return d;
}

template <class T>
void writeAll(hid_t d, const std::string& file, const std::string& path, const T* data, std::size_t n) {
  if (n > 0 && H5Dwrite(d, H5Type<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    writeFail(file, path, "cannot write data");
}

template <class T>
void writeAll(hid_t d, const std::string& file, const std::string& path, const std::vector<T>& data) {
  writeAll(d, file, path, data.data(), data.size());
}

std::vector<hsize_t> extent(hid_t d) {
  Hid space(H5Dget_space(d), H5Sclose);
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

// Length of the 1-D dimension scale at `path`.
hsize_t scaleLengthIn(hid_t f, const std::string& file, const std::string& path) {
  Hid s(H5Dopen2(f, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!s.ok()) writeFail(file, path, "no such scale");
  if (H5DSis_scale(s.get()) <= 0) writeFail(file, path, "is not a dimension scale");
  const auto dims = extent(s.get());
  if (dims.size() != 1) writeFail(file, path, "a scale must be 1-D");
  return dims[0];
}

// Replaces attribute `name` of `obj` by a new one of the given type and shape.
Hid newAttr(hid_t obj, const std::string& file, const std::string& object, const std::string& name,
            hid_t type, hid_t space) {
  static const char* const reserved[] = {"CLASS", "NAME", "REFERENCE_LIST", "DIMENSION_LIST"};
  if (name.empty() || std::find(std::begin(reserved), std::end(reserved), name) != std::end(reserved))
    throw OutputError(file, object,
                      "attribute name '" + name + "' is empty or reserved for dimension scales");
  const htri_t there = H5Aexists(obj, name.c_str());
  if (there < 0 || (there > 0 && H5Adelete(obj, name.c_str()) < 0))
    writeFail(file, object, "cannot replace attribute '" + name + "'");
  Hid a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok()) writeFail(file, object, "cannot create attribute '" + name + "'");
  return a;
}

void writeStringAttr(hid_t obj, const std::string& file, const std::string& object, const std::string& name,
                     const std::string& value) {
  if (value.find('\0') != std::string::npos)
    throw OutputError(file, object, "attribute '" + name + "' contains a NUL character");
  // The size counts the terminating NUL, as H5DS does for NAME, and is at least 2: h5netcdf hands
  // 1-byte strings back as bytes rather than str.
  std::string buf = value;
  buf.resize(std::max<std::size_t>(value.size() + 1, 2), '\0');
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.ok() || H5Tset_size(type.get(), buf.size()) < 0 ||
      H5Tset_strpad(type.get(), H5T_STR_NULLTERM) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    writeFail(file, object, "cannot make string type for attribute '" + name + "'");
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid a = newAttr(obj, file, object, name, type.get(), space.get());
  if (H5Awrite(a.get(), type.get(), buf.data()) < 0)
    writeFail(file, object, "cannot write attribute '" + name + "'");
}

template <class T>
void writeNumericAttr(hid_t obj, const std::string& file, const std::string& object, const std::string& name,
                      const T* values, std::size_t n, bool scalar) {
  const hsize_t dim = n;
  Hid space(scalar   ? H5Screate(H5S_SCALAR)
            : n == 0 ? H5Screate(H5S_NULL)
                     : H5Screate_simple(1, &dim, nullptr),
            H5Sclose);
  if (!space.ok()) writeFail(file, object, "cannot make dataspace for attribute '" + name + "'");
  Hid a = newAttr(obj, file, object, name, H5Type<T>::stored(), space.get());
  if (n > 0 && H5Awrite(a.get(), H5Type<T>::mem(), values) < 0)
    writeFail(file, object, "cannot write attribute '" + name + "'");
}

void describe(hid_t d, const std::string& file, const std::string& path, const std::string& units,
              const std::string& long_name) {
  writeStringAttr(d, file, path, "units", units);
  writeStringAttr(d, file, path, "long_name", long_name);
}

}  // namespace

// ---- H5Writer -----------------------------------------------------------------------------------

H5Writer::H5Writer(const std::string& path)
    : m_path(path), m_tmp(newTempPath(path)) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Hid fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // CLOSE_SEMI: H5Fclose fails instead of deferring the close while objects are still open, so the
  // rename in commit() never races a pending flush.
  if (!fcpl.ok() || !fapl.ok() ||
      H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0 ||
      H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI) < 0) {
    releaseTempPath(m_tmp);
    writeFail(path, "", "cannot set up file properties");
  }
  m_file = H5Fcreate(m_tmp.c_str(), H5F_ACC_EXCL, fcpl.get(), fapl.get());
  if (m_file < 0) {
    const std::string why = systemError(hdf5Detail());
    discardTempPath(m_tmp);
    throw OutputError(path, "", "cannot create temporary file " + m_tmp + ": " + why);
  }
}

H5Writer::~H5Writer() {
  if (m_committed) return;
  closeScales();
  if (m_file >= 0) H5Fclose(m_file);
  discardTempPath(m_tmp);
}

std::int64_t H5Writer::file() const {
  if (m_committed) throw OutputError(m_path, "", "writer already committed");
  if (m_file < 0) throw OutputError(m_path, "", "file is not open (a commit failed)");
  return m_file;
}

void H5Writer::commit() {
  const hid_t f = file();
  checkAttachedLengths();
  writeReferenceLists();
  closeScales();
  // The id is given up whether or not the close succeeds: a failed H5Fclose (full disk while
  // flushing) must not be repeated by the destructor, which only removes the temporary file.
  m_file = -1;
  if (H5Fclose(f) < 0) writeFail(m_path, "", "cannot close " + m_tmp + " (disk full?)");  // H5Fclose flushes
  commitTempPath(m_tmp, m_path);
  m_committed = true;
}

void H5Writer::group(const std::string& name) { ensureGroup(absPath(name)); }

void H5Writer::ensureGroup(const std::string& group) {
  if (m_groups.count(group) > 0) return;
  ensureGroupIn(file(), m_path, group);
  m_groups.insert(group);
}

void H5Writer::created(const std::string& dataset, std::vector<std::uint64_t> dims, bool scale) {
  m_created[dataset] = {std::move(dims), scale};
}

// A scale this writer made is known; any other path is asked of the file (its error messages).
std::uint64_t H5Writer::scaleLength(const std::string& scale) const {
  const auto it = m_created.find(scale);
  if (it == m_created.end() || !it->second.scale) return scaleLengthIn(file(), m_path, scale);
  return it->second.dims.at(0);
}

void H5Writer::closeScales() {
  for (const auto& s : m_scales) H5Dclose(s.second.id);
  m_scales.clear();
}

template <class T>
void H5Writer::writeScaleImpl(const std::string& group, const std::string& name, const std::vector<T>& values,
                              const std::string& units, const std::string& long_name) {
  const std::string g = absPath(group), p = join(g, name);
  checkName(m_path, g, name);
  checkDescription(m_path, p, units, long_name);
  ensureGroup(g);
  Hid d = createDataset(file(), m_path, p, H5Type<T>::stored(), {values.size()}, 0);
  writeAll(d.get(), m_path, p, values);
  describe(d.get(), m_path, p, units, long_name);
  if (H5DSset_scale(d.get(), name.c_str()) < 0) writeFail(m_path, p, "cannot make a dimension scale");
  created(p, {values.size()}, true);
}

void H5Writer::writeScale(const std::string& group, const std::string& name,
                          const std::vector<double>& values, const std::string& units,
                          const std::string& long_name) {
  writeScaleImpl(group, name, values, units, long_name);
}

// The dimension-scale attributes in the layout of HDF5 1.10's H5DSattach_scale (hl/src/H5DS.c),
// each written once: DIMENSION_LIST on the dataset here (per axis a variable-length list of object
// references to its scales), REFERENCE_LIST on each scale at commit (per attached axis the
// dataset's object reference and the axis, in attach order). H5DSattach_scale rewrites the scale's
// whole REFERENCE_LIST and opens every dataset already in it at each attach, which is quadratic
// in the series of one scale (/trajectory/time has ~80).
void H5Writer::attach(hid_t dataset_id, const std::string& dataset, const std::vector<std::string>& scales) {
  const auto fail = [&](std::size_t dim) {
    writeFail(m_path, dataset, "cannot attach scale " + scales[dim] + " to axis " + std::to_string(dim));
  };
  std::vector<hobj_ref_t> to_scale(scales.size());
  for (std::size_t dim = 0; dim < scales.size(); ++dim) {
    auto s = m_scales.find(scales[dim]);
    if (s == m_scales.end()) {
      OpenScale open{H5Dopen2(file(), scales[dim].c_str(), H5P_DEFAULT), 0};
      if (open.id < 0) fail(dim);
      s = m_scales.emplace(scales[dim], open).first;  // closed by closeScales() from here on
      hobj_ref_t ref = 0;
      if (H5Rcreate(&ref, open.id, ".", H5R_OBJECT, -1) < 0) fail(dim);
      s->second.ref = ref;
    }
    to_scale[dim] = s->second.ref;
  }
  hobj_ref_t self = 0;
  if (H5Rcreate(&self, dataset_id, ".", H5R_OBJECT, -1) < 0) fail(0);
  std::vector<hvl_t> lists(scales.size());
  for (std::size_t dim = 0; dim < scales.size(); ++dim) lists[dim] = {1, &to_scale[dim]};
  const hsize_t rank = scales.size();
  Hid type(H5Tvlen_create(H5T_STD_REF_OBJ), H5Tclose);
  Hid space(H5Screate_simple(1, &rank, nullptr), H5Sclose);
  if (!type.ok() || !space.ok()) fail(0);
  Hid a(H5Acreate2(dataset_id, "DIMENSION_LIST", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok() || H5Awrite(a.get(), type.get(), lists.data()) < 0) fail(0);
  for (std::size_t dim = 0; dim < scales.size(); ++dim)
    m_attachments.push_back({dataset, scales[dim], static_cast<unsigned>(dim), self});
}

void H5Writer::writeReferenceLists() {
  struct Entry {  // H5DS's ds_list_t
    hobj_ref_t dataset;
    int dimension;
  };
  std::map<std::string, std::vector<Entry>> lists;
  for (const auto& a : m_attachments) lists[a.scale].push_back({a.dataset_ref, static_cast<int>(a.dim)});
  Hid type(H5Tcreate(H5T_COMPOUND, sizeof(Entry)), H5Tclose);
  if (!type.ok() || H5Tinsert(type.get(), "dataset", HOFFSET(Entry, dataset), H5T_STD_REF_OBJ) < 0 ||
      H5Tinsert(type.get(), "dimension", HOFFSET(Entry, dimension), H5T_NATIVE_INT) < 0)
    writeFail(m_path, "", "cannot make the REFERENCE_LIST type");
  for (const auto& [scale, entries] : lists) {
    const hsize_t n = entries.size();
    Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    Hid a(H5Acreate2(m_scales.at(scale).id, "REFERENCE_LIST", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
          H5Aclose);
    if (!space.ok() || !a.ok() || H5Awrite(a.get(), type.get(), entries.data()) < 0)
      writeFail(m_path, scale, "cannot write the scale's REFERENCE_LIST");
  }
}

template <class T>
void H5Writer::writeSeriesImpl(const std::string& group, const std::string& name, const std::string& scale,
                               const T* data, std::size_t n, const std::string& units,
                               const std::string& long_name) {
  const std::string g = absPath(group), p = join(g, name), sp = scalePath(g, scale);
  checkName(m_path, g, name);
  checkDescription(m_path, p, units, long_name);
  ensureGroup(g);
  const hsize_t len = scaleLength(sp);
  if (len != n)
    throw OutputError(m_path, p, "has " + std::to_string(n) + " values but scale " + sp + " has " + std::to_string(len));
  Hid d = createDataset(file(), m_path, p, H5Type<T>::stored(), {n}, 0);
  writeAll(d.get(), m_path, p, data, n);
  describe(d.get(), m_path, p, units, long_name);
  created(p, {n}, false);
  attach(d.get(), p, {sp});
}

void H5Writer::writeSeries(const std::string& group, const std::string& name, const std::string& scale,
                           const std::vector<double>& data, const std::string& units,
                           const std::string& long_name) {
  writeSeriesImpl(group, name, scale, data.data(), data.size(), units, long_name);
}

void H5Writer::writeSeries(const std::string& group, const std::string& name, const std::string& scale,
                           const double* data, std::size_t n, const std::string& units,
                           const std::string& long_name) {
  writeSeriesImpl(group, name, scale, data, n, units, long_name);
}

void H5Writer::write2D(const std::string& group, const std::string& name,
                       const std::array<std::string, 2>& scales, const std::vector<double>& data,
                       const std::string& units, const std::string& long_name) {
  const std::string g = absPath(group), p = join(g, name);
  const std::string rowScale = scalePath(g, scales[0]), colScale = scalePath(g, scales[1]);
  checkName(m_path, g, name);
  checkDescription(m_path, p, units, long_name);
  ensureGroup(g);
  const hsize_t rows = scaleLength(rowScale), cols = scaleLength(colScale);
  if (data.size() != rows * cols)
    throw OutputError(m_path, p,
                      "has " + std::to_string(data.size()) + " values but scales " + rowScale + " x " +
                          colScale + " need " + std::to_string(rows) + " x " + std::to_string(cols));
  Hid d = createDataset(file(), m_path, p, H5T_IEEE_F64LE, {rows, cols}, 0);
  writeAll(d.get(), m_path, p, data);
  describe(d.get(), m_path, p, units, long_name);
  created(p, {rows, cols}, false);
  attach(d.get(), p, {rowScale, colScale});
}

void H5Writer::createAppendableScale(const std::string& group, const std::string& name, H5Numeric type,
                                     const std::string& units, const std::string& long_name,
                                     std::size_t chunk) {
  const std::string g = absPath(group), p = join(g, name);
  checkName(m_path, g, name);
  checkDescription(m_path, p, units, long_name);
  if (chunk == 0) throw OutputError(m_path, p, "chunk size must be positive");
  ensureGroup(g);
  Hid d = createDataset(file(), m_path, p, storedType(type), {0}, chunk);
  describe(d.get(), m_path, p, units, long_name);
  if (H5DSset_scale(d.get(), name.c_str()) < 0) writeFail(m_path, p, "cannot make a dimension scale");
  created(p, {0}, true);
}

void H5Writer::createAppendableSeries(const std::string& group, const std::string& name,
                                      const std::string& scale, H5Numeric type, const std::string& units,
                                      const std::string& long_name, std::size_t chunk) {
  const std::string g = absPath(group), p = join(g, name), sp = scalePath(g, scale);
  checkName(m_path, g, name);
  checkDescription(m_path, p, units, long_name);
  if (chunk == 0) throw OutputError(m_path, p, "chunk size must be positive");
  ensureGroup(g);
  scaleLength(sp);  // checks that it is a scale
  Hid d = createDataset(file(), m_path, p, storedType(type), {0}, chunk);
  describe(d.get(), m_path, p, units, long_name);
  created(p, {0}, false);
  attach(d.get(), p, {sp});
}

template <class T>
void H5Writer::appendImpl(const std::string& group, const std::string& name, const std::vector<T>& data) {
  const std::string p = join(absPath(group), name);
  Hid d(H5Dopen2(file(), p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) writeFail(m_path, p, "no such dataset");
  Hid stored(H5Dget_type(d.get()), H5Tclose);
  if (H5Tequal(stored.get(), H5Type<T>::stored()) <= 0)
    throw OutputError(m_path, p, "cannot append values of another element type than the dataset's");
  Hid plist(H5Dget_create_plist(d.get()), H5Pclose);
  const auto dims = extent(d.get());
  if (dims.size() != 1 || H5Pget_layout(plist.get()) != H5D_CHUNKED)
    throw OutputError(m_path, p, "is not appendable (create it with createAppendable*)");
  if (data.empty()) return;
  const hsize_t start = dims[0], count = data.size(), total = start + count;
  if (H5Dset_extent(d.get(), &total) < 0) writeFail(m_path, p, "cannot extend dataset");
  if (const auto c = m_created.find(p); c != m_created.end()) c->second.dims.at(0) = total;
  Hid fspace(H5Dget_space(d.get()), H5Sclose);
  Hid mspace(H5Screate_simple(1, &count, nullptr), H5Sclose);
  if (!fspace.ok() || !mspace.ok() ||
      H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr) < 0 ||
      H5Dwrite(d.get(), H5Type<T>::mem(), mspace.get(), fspace.get(), H5P_DEFAULT, data.data()) < 0)
    writeFail(m_path, p, "cannot append data");
}

void H5Writer::appendSeries(const std::string& group, const std::string& name,
                            const std::vector<double>& data) {
  appendImpl(group, name, data);
}

void H5Writer::checkAttachedLengths() const {
  for (const auto& a : m_attachments) {
    const hsize_t n = m_created.at(a.dataset).dims.at(a.dim), ns = scaleLength(a.scale);
    if (n != ns)
      throw OutputError(m_path, a.dataset,
                        "axis " + std::to_string(a.dim) + " has " + std::to_string(n) + " values but scale " +
                            a.scale + " has " + std::to_string(ns));
  }
}

namespace {
constexpr std::size_t kTextConversionBuffer = 4096;  // bytes; one element needs sizeof(char*)
}  // namespace

void H5Writer::writeText(const std::string& group, const std::string& name, const std::string& text,
                         const std::string& long_name) {
  const std::string g = absPath(group), path = (g == "/" ? "" : g) + "/" + name;
  ensureGroup(g);
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.ok() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    writeFail(m_path, path, "cannot make string type");
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid d(H5Dcreate2(file(), path.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!space.ok() || !d.ok()) writeFail(m_path, path, "cannot create text dataset");
  // The write converts one variable-length element; HDF5's default conversion and background
  // buffers (1 MiB each, zeroed at every write) are far more than it needs.
  Hid dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  if (!dxpl.ok() || H5Pset_buffer(dxpl.get(), kTextConversionBuffer, nullptr, nullptr) < 0)
    writeFail(m_path, path, "cannot set up the text transfer");
  const char* data = text.c_str();
  if (H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, dxpl.get(), &data) < 0)
    writeFail(m_path, path, "cannot write text dataset");
  describe(d.get(), m_path, path, "1", long_name);
}

void writeProvenance(H5Writer& w, const std::map<std::string, std::string>& prov) {
  for (const auto& [k, v] : prov) {
    if (k.rfind("input_text", 0) == 0) {
      const std::string n = k.substr(std::string("input_text").size());  // "" or "_2", ...
      const auto file = prov.find("input_file" + n);
      w.writeText("/", k, v, "text of input file " + (file == prov.end() ? k : file->second));
    } else {
      w.setStringAttr("/", k, v);
    }
  }
}

void H5Writer::setStringAttr(const std::string& object, const std::string& name, const std::string& value) {
  const std::string p = absPath(object);
  Hid o = openObject(file(), m_path, p);
  writeStringAttr(o.get(), m_path, p, name, value);
}

void H5Writer::setDoubleAttr(const std::string& object, const std::string& name, double value) {
  const std::string p = absPath(object);
  Hid o = openObject(file(), m_path, p);
  writeNumericAttr(o.get(), m_path, p, name, &value, 1, true);
}

void H5Writer::setIntAttr(const std::string& object, const std::string& name, std::int64_t value) {
  const std::string p = absPath(object);
  Hid o = openObject(file(), m_path, p);
  writeNumericAttr(o.get(), m_path, p, name, &value, 1, true);
}

template <class T>
void H5Writer::setArrayAttrImpl(const std::string& object, const std::string& name,
                                const std::vector<T>& values) {
  const std::string p = absPath(object);
  Hid o = openObject(file(), m_path, p);
  writeNumericAttr(o.get(), m_path, p, name, values.data(), values.size(), false);
}

void H5Writer::setDoubleArrayAttr(const std::string& object, const std::string& name,
                                  const std::vector<double>& values) {
  setArrayAttrImpl(object, name, values);
}

void H5Writer::setInt8ArrayAttr(const std::string& object, const std::string& name,
                                const std::vector<std::int8_t>& values) {
  setArrayAttrImpl(object, name, values);
}

void H5Writer::setInt32ArrayAttr(const std::string& object, const std::string& name,
                                 const std::vector<std::int32_t>& values) {
  setArrayAttrImpl(object, name, values);
}

// The templates the header's integer overloads call.
#define LVSIM_H5_INSTANTIATE(T)                                                                           \
  template void H5Writer::writeScaleImpl(const std::string&, const std::string&, const std::vector<T>&,   \
                                         const std::string&, const std::string&);                         \
  template void H5Writer::writeSeriesImpl(const std::string&, const std::string&, const std::string&,     \
                                          const T*, std::size_t, const std::string&, const std::string&); \
  template void H5Writer::appendImpl(const std::string&, const std::string&, const std::vector<T>&);
LVSIM_H5_INSTANTIATE(std::int8_t)
LVSIM_H5_INSTANTIATE(std::int32_t)
LVSIM_H5_INSTANTIATE(std::int64_t)
#undef LVSIM_H5_INSTANTIATE

// ---- H5Reader -----------------------------------------------------------------------------------

namespace {

struct Listing {
  H5I_type_t want;
  std::vector<std::string> names;
};

// Broken soft or external links open as nothing and are neither groups nor datasets.
herr_t collectMember(hid_t g, const char* name, const H5L_info_t*, void* out) {
  auto* l = static_cast<Listing*>(out);
  const hid_t o = H5Oopen(g, name, H5P_DEFAULT);
  if (o < 0) return 0;
  if (H5Iget_type(o) == l->want) l->names.emplace_back(name);
  H5Oclose(o);
  return 0;
}

std::vector<std::string> members(hid_t f, const std::string& file, const std::string& group,
                                 H5I_type_t want) {
  const std::string p = absPath(group);
  Hid g(H5Gopen2(f, p.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) readFail(file, p, "no such group");
  Listing l{want, {}};
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collectMember, &l) < 0)
    readFail(file, p, "cannot list group");
  H5Eclear2(H5E_DEFAULT);  // from skipped broken links
  return l.names;
}

// Reads a numeric dataset of rank `rank` as T; integers only if T is integral.
template <class T>
std::vector<T> readNumeric(hid_t f, const std::string& file, const std::string& dataset, std::size_t rank,
                           std::vector<hsize_t>& dims) {
  const std::string p = absPath(dataset);
  Hid d(H5Dopen2(f, p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) readFail(file, p, "no such dataset");
  Hid type(H5Dget_type(d.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && (std::is_integral_v<T> || cls != H5T_FLOAT))
    throw InputError(file, p, 0,
                     std::is_integral_v<T> ? "is not an integer dataset" : "is not a numeric dataset");
  dims = extent(d.get());
  if (dims.size() != rank)
    throw InputError(
        file, p, 0,
        "expected a " + std::to_string(rank) + "-D dataset, found rank " + std::to_string(dims.size()));
  hsize_t n = 1;
  for (hsize_t k : dims) n *= k;
  std::vector<T> out(n);
  if (n > 0 && H5Dread(d.get(), H5Type<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    readFail(file, p, "cannot read data");
  return out;
}

Hid openAttr(hid_t f, const std::string& file, const std::string& object, const std::string& name) {
  const std::string p = absPath(object);
  Hid a(H5Aopen_by_name(f, p.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok()) readFail(file, p, "no attribute '" + name + "'");
  return a;
}

hssize_t attrPoints(hid_t a) {
  Hid space(H5Aget_space(a), H5Sclose);
  return H5Sget_simple_extent_npoints(space.get());
}

template <class T>
std::vector<T> readNumericAttr(hid_t f, const std::string& file, const std::string& object,
                               const std::string& name) {
  Hid a = openAttr(f, file, object, name);
  Hid type(H5Aget_type(a.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && (std::is_integral_v<T> || cls != H5T_FLOAT))
    throw InputError(file, absPath(object), 0,
                     "attribute '" + name + "' is not " + (std::is_integral_v<T> ? "an integer" : "numeric"));
  std::vector<T> out(static_cast<std::size_t>(std::max<hssize_t>(attrPoints(a.get()), 0)));
  if (!out.empty() && H5Aread(a.get(), H5Type<T>::mem(), out.data()) < 0)
    readFail(file, absPath(object), "cannot read attribute '" + name + "'");
  return out;
}

template <class T>
T readScalarAttr(hid_t f, const std::string& file, const std::string& object, const std::string& name) {
  const auto v = readNumericAttr<T>(f, file, object, name);
  if (v.size() != 1)
    throw InputError(file, absPath(object), 0,
                     "attribute '" + name + "' has " + std::to_string(v.size()) + " values, expected one");
  return v[0];
}

}  // namespace

H5Reader::H5Reader(const std::string& path) : m_path(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (::access(path.c_str(), R_OK) != 0)
    throw InputError(path, "", 0, std::string("cannot read file: ") + std::strerror(errno));
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) throw InputError(path, "", 0, "not a regular file");
  const htri_t isHdf5 = H5Fis_hdf5(path.c_str());
  if (isHdf5 == 0) throw InputError(path, "", 0, "not an HDF5 file");
  if (isHdf5 < 0) readFail(path, "", "cannot open file");
  m_file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (m_file < 0) readFail(path, "", "cannot open file");
}

H5Reader::~H5Reader() {
  if (m_file >= 0) H5Fclose(m_file);
}

std::vector<std::string> H5Reader::groups(const std::string& group) const {
  return members(m_file, m_path, group, H5I_GROUP);
}

std::vector<std::string> H5Reader::datasets(const std::string& group) const {
  return members(m_file, m_path, group, H5I_DATASET);
}

bool H5Reader::exists(const std::string& object) const {
  const htri_t ok = H5LTpath_valid(m_file, absPath(object).c_str(), 1);
  H5Eclear2(H5E_DEFAULT);
  return ok > 0;
}

std::vector<double> H5Reader::readSeries(const std::string& dataset) const {
  std::vector<hsize_t> dims;
  return readNumeric<double>(m_file, m_path, dataset, 1, dims);
}

std::vector<std::int64_t> H5Reader::readIntSeries(const std::string& dataset) const {
  std::vector<hsize_t> dims;
  return readNumeric<std::int64_t>(m_file, m_path, dataset, 1, dims);
}

H5Matrix H5Reader::read2D(const std::string& dataset) const {
  std::vector<hsize_t> dims;
  H5Matrix m;
  m.data = readNumeric<double>(m_file, m_path, dataset, 2, dims);
  m.rows = dims[0];
  m.cols = dims[1];
  return m;
}

std::string H5Reader::scaleName(const std::string& dataset, unsigned dim) const {
  const std::string p = absPath(dataset);
  Hid d(H5Dopen2(m_file, p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) readFail(m_path, p, "no such dataset");
  if (dim >= extent(d.get()).size()) throw InputError(m_path, p, 0, "has no axis " + std::to_string(dim));
  if (H5DSis_scale(d.get()) > 0 && dim == 0) {  // a scale is its own coordinate
    const ssize_t len = H5DSget_scale_name(d.get(), nullptr, 0);
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(len, 0)) + 1, '\0');
    H5DSget_scale_name(d.get(), name.data(), name.size());
    name.resize(name.size() - 1);
    return name;
  }
  std::string name;
  auto firstName = [](hid_t, unsigned, hid_t scale, void* out) -> herr_t {
    const ssize_t len = H5DSget_scale_name(scale, nullptr, 0);
    if (len < 0) return -1;
    auto* s = static_cast<std::string*>(out);
    s->assign(static_cast<std::size_t>(len) + 1, '\0');
    H5DSget_scale_name(scale, s->data(), s->size());
    s->resize(static_cast<std::size_t>(len));
    return 1;  // stop at the first scale
  };
  if (H5DSget_num_scales(d.get(), dim) <= 0 ||
      H5DSiterate_scales(d.get(), dim, nullptr, firstName, &name) < 0)
    throw InputError(m_path, p, 0, "axis " + std::to_string(dim) + " has no dimension scale" + hdf5Detail());
  return name;
}

bool H5Reader::hasAttr(const std::string& object, const std::string& name) const {
  const htri_t there = H5Aexists_by_name(m_file, absPath(object).c_str(), name.c_str(), H5P_DEFAULT);
  if (there < 0) readFail(m_path, absPath(object), "no such group or dataset");
  return there > 0;
}

std::string H5Reader::stringAttr(const std::string& object, const std::string& name) const {
  const std::string p = absPath(object);
  Hid a = openAttr(m_file, m_path, p, name);
  Hid type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw InputError(m_path, p, 0, "attribute '" + name + "' is not a string");
  if (attrPoints(a.get()) != 1)
    throw InputError(m_path, p, 0, "attribute '" + name + "' is not a single string");
  if (H5Tis_variable_str(type.get()) > 0) {
    char* s = nullptr;
    if (H5Aread(a.get(), type.get(), &s) < 0) readFail(m_path, p, "cannot read attribute '" + name + "'");
    std::string out = s != nullptr ? s : "";
    H5free_memory(s);
    return out;
  }
  std::vector<char> buf(H5Tget_size(type.get()), '\0');
  if (H5Aread(a.get(), type.get(), buf.data()) < 0)
    readFail(m_path, p, "cannot read attribute '" + name + "'");
  std::string out(buf.data(), strnlen(buf.data(), buf.size()));
  if (H5Tget_strpad(type.get()) == H5T_STR_SPACEPAD) out.erase(out.find_last_not_of(' ') + 1);
  return out;
}

double H5Reader::doubleAttr(const std::string& object, const std::string& name) const {
  return readScalarAttr<double>(m_file, m_path, object, name);
}

std::int64_t H5Reader::intAttr(const std::string& object, const std::string& name) const {
  return readScalarAttr<std::int64_t>(m_file, m_path, object, name);
}

std::vector<double> H5Reader::doubleArrayAttr(const std::string& object, const std::string& name) const {
  return readNumericAttr<double>(m_file, m_path, object, name);
}

std::vector<std::int64_t> H5Reader::intArrayAttr(const std::string& object, const std::string& name) const {
  return readNumericAttr<std::int64_t>(m_file, m_path, object, name);
}

}  // namespace lvsim

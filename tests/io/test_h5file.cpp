#include <gtest/gtest.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/h5file.hpp"

namespace fs = std::filesystem;
using lvsim::H5Numeric;
using lvsim::H5Reader;
using lvsim::H5Writer;
using lvsim::InputError;
using lvsim::OutputError;

namespace {

// A fresh directory per test, removed afterwards.
class H5File : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "lvsim_h5_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir = tmpl;
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
  // Entries of the directory: proves that no temporary file is left behind.
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
  }
  fs::path dir;
};

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Values whose bits a lossy path would change: -0, subnormals, extremes, non-terminating binaries.
std::vector<double> awkwardDoubles(std::size_t n) {
  std::vector<double> v;
  const double special[] = {-0.0,
                            std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::min(),
                            1.0 / 3.0,
                            std::nextafter(1.0, 2.0),
                            std::numeric_limits<double>::infinity(),
                            M_PI};
  for (std::size_t i = 0; i < n; ++i) v.push_back(i < 8 ? special[i] : std::sin(0.37 * i) * 1e-3);
  return v;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "<no exception>";
}

}  // namespace

TEST_F(H5File, RoundTripIsBitwise) {
  const std::string path = file("run.h5");
  std::vector<double> time, beta = awkwardDoubles(11), diag(3 * 4);
  for (int i = 0; i < 11; ++i) time.push_back(0.1 * i);
  for (std::size_t i = 0; i < diag.size(); ++i) diag[i] = -1.0 / (1.0 + i);
  const std::vector<std::int8_t> mode = {0, 1, 1, -1, 0, 0, 1, -1, -1, 0, 127};
  const std::vector<std::int32_t> order = {1, 2, 3, 4, 5, 5, 5, 4, 3, 2, -2147483647 - 1};
  const std::vector<std::int64_t> event = {0, 1}, kind = {std::numeric_limits<std::int64_t>::min(),
                                                          std::numeric_limits<std::int64_t>::max()};
  {
    H5Writer w(path);
    w.writeScale("trajectory", "time", time, "s", "flight time");
    w.writeSeries("trajectory", "beta", "time", beta, "rad", "engine gimbal angle");
    w.writeSeries("/trajectory/", "gimbal_mode", "time", mode, "1", "gimbal mode");
    w.writeSeries("trajectory", "order", "/trajectory/time", order, "1", "method order");
    w.writeScale("events", "event", event, "1", "event index");
    w.writeSeries("events", "kind", "event", kind, "1", "event kind");
    w.writeScale("diagnostics", "time_diag", {0.0, 1.0, 2.0}, "s", "diagnostic time");
    w.writeScale("diagnostics", "mode", std::vector<std::int64_t>{1, 2, 3, 4}, "1", "mode index");
    w.write2D("diagnostics", "eig_re", {"time_diag", "mode"}, diag, "1/s", "eigenvalue real part");
    w.group("config/solver");
    w.setStringAttr("/", "title", "lvsim round trip \xce\xb2");  // UTF-8 beta
    w.setStringAttr("/", "empty", "");
    w.setStringAttr("/", "title", "replaced");
    w.setDoubleAttr("config/solver", "rtol", 1e-8);
    w.setIntAttr("/config/solver", "max_steps", -5000000000LL);
    w.setDoubleArrayAttr("trajectory/beta", "valid_range", {-0.0898844564, 0.0898844564});
    w.setDoubleArrayAttr("trajectory", "nothing", {});
    w.setInt8ArrayAttr("trajectory/gimbal_mode", "flag_values", {0, 1, -1});
    w.commit();
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(entries(), 1u);
  H5Reader r(path);
  EXPECT_EQ(r.groups(), (std::vector<std::string>{"config", "diagnostics", "events", "trajectory"}));
  EXPECT_EQ(r.groups("config"), (std::vector<std::string>{"solver"}));
  EXPECT_EQ(r.datasets("/trajectory"), (std::vector<std::string>{"beta", "gimbal_mode", "order", "time"}));
  EXPECT_TRUE(sameBits(r.readSeries("trajectory/time"), time));
  EXPECT_TRUE(sameBits(r.readSeries("trajectory/beta"), beta));
  EXPECT_EQ(r.readIntSeries("trajectory/gimbal_mode"), std::vector<std::int64_t>(mode.begin(), mode.end()));
  EXPECT_EQ(r.readIntSeries("trajectory/order"), std::vector<std::int64_t>(order.begin(), order.end()));
  EXPECT_EQ(r.readIntSeries("events/kind"), kind);
  EXPECT_TRUE(sameBits(r.readSeries("trajectory/gimbal_mode"), {0, 1, 1, -1, 0, 0, 1, -1, -1, 0, 127}));
  const auto m = r.read2D("diagnostics/eig_re");
  EXPECT_EQ(m.rows, 3u);
  EXPECT_EQ(m.cols, 4u);
  EXPECT_TRUE(sameBits(m.data, diag));
  EXPECT_EQ(r.scaleName("trajectory/beta", 0), "time");
  EXPECT_EQ(r.scaleName("trajectory/time", 0), "time");
  EXPECT_EQ(r.scaleName("diagnostics/eig_re", 0), "time_diag");
  EXPECT_EQ(r.scaleName("diagnostics/eig_re", 1), "mode");
  EXPECT_EQ(r.stringAttr("trajectory/beta", "units"), "rad");
  EXPECT_EQ(r.stringAttr("trajectory/gimbal_mode", "units"), "1");
  EXPECT_EQ(r.stringAttr("diagnostics/eig_re", "long_name"), "eigenvalue real part");
  EXPECT_EQ(r.stringAttr("/", "title"), "replaced");
  EXPECT_EQ(r.stringAttr("/", "empty"), "");
  EXPECT_EQ(r.doubleAttr("config/solver", "rtol"), 1e-8);
  EXPECT_EQ(r.intAttr("config/solver", "max_steps"), -5000000000LL);
  EXPECT_TRUE(sameBits(r.doubleArrayAttr("trajectory/beta", "valid_range"), {-0.0898844564, 0.0898844564}));
  EXPECT_TRUE(r.doubleArrayAttr("trajectory", "nothing").empty());
  EXPECT_EQ(r.intArrayAttr("trajectory/gimbal_mode", "flag_values"), (std::vector<std::int64_t>{0, 1, -1}));
  EXPECT_TRUE(r.hasAttr("trajectory/time", "long_name"));
  EXPECT_FALSE(r.hasAttr("trajectory/time", "missing"));
  EXPECT_TRUE(r.exists("/config/solver"));
  EXPECT_FALSE(r.exists("/config/nothing/deeper"));
}

// The writer makes DIMENSION_LIST and REFERENCE_LIST itself (once per dataset and scale, not one
// H5DSattach_scale per axis): HDF5's dimension-scale API must read them as its own, and their
// types must be those H5DSattach_scale gives them (compared with a file it wrote).
TEST_F(H5File, ScalesAreAttachedAsHdf5WouldAttachThem) {
  const std::string path = file("scales.h5"), ref_path = file("h5ds.h5");
  {
    H5Writer w(path);
    w.writeScale("g", "time", {0.0, 1.0, 2.0}, "s", "time");
    for (const char* name : {"a", "b", "c"}) w.writeSeries("g", name, "time", {1.0, 2.0, 3.0}, "1", name);
    w.writeScale("g", "k", std::vector<std::int64_t>{0, 1}, "1", "index");
    w.write2D("g", "m", {"time", "k"}, std::vector<double>(6, 0.5), "1", "matrix");
    w.createAppendableSeries("g", "grown", "k", H5Numeric::Float64, "1", "appended");
    w.appendSeries("g", "grown", {4.0, 5.0});
    w.commit();
  }
  {  // the same shapes attached by HDF5 itself
    const hid_t f = H5Fcreate(ref_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t n = 3, dims[2] = {3, 2};
    const hid_t s1 = H5Screate_simple(1, &n, nullptr), s2 = H5Screate_simple(2, dims, nullptr);
    const hid_t scale = H5Dcreate2(f, "time", H5T_IEEE_F64LE, s1, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t data = H5Dcreate2(f, "m", H5T_IEEE_F64LE, s2, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5DSset_scale(scale, "time");
    H5DSattach_scale(data, scale, 0);
    H5Dclose(data), H5Dclose(scale), H5Sclose(s1), H5Sclose(s2), H5Fclose(f);
  }
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t ref = H5Fopen(ref_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(ref, 0);
  const hid_t time = H5Dopen2(f, "g/time", H5P_DEFAULT), k = H5Dopen2(f, "g/k", H5P_DEFAULT);
  for (const char* name : {"g/a", "g/b", "g/c", "g/m"}) {
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    EXPECT_EQ(H5DSis_attached(d, time, 0), 1) << name;
    EXPECT_EQ(H5DSget_num_scales(d, 0), 1) << name;
    H5Dclose(d);
  }
  const hid_t m = H5Dopen2(f, "g/m", H5P_DEFAULT), grown = H5Dopen2(f, "g/grown", H5P_DEFAULT);
  EXPECT_EQ(H5DSis_attached(m, k, 1), 1);
  EXPECT_EQ(H5DSis_attached(m, time, 1), 0);
  EXPECT_EQ(H5DSis_attached(grown, k, 0), 1);
  const auto entries = [](hid_t obj, const char* attr) {
    const hid_t a = H5Aopen(obj, attr, H5P_DEFAULT), sp = H5Aget_space(a);
    const hssize_t n = H5Sget_simple_extent_npoints(sp);
    H5Sclose(sp), H5Aclose(a);
    return n;
  };
  EXPECT_EQ(entries(time, "REFERENCE_LIST"), 4);  // a, b, c, m axis 0
  EXPECT_EQ(entries(k, "REFERENCE_LIST"), 2);     // m axis 1, grown
  EXPECT_EQ(entries(m, "DIMENSION_LIST"), 2);
  const hid_t ref_time = H5Dopen2(ref, "time", H5P_DEFAULT), ref_m = H5Dopen2(ref, "m", H5P_DEFAULT);
  for (const auto& [ours, theirs, attr] : {std::make_tuple(time, ref_time, "REFERENCE_LIST"),
                                           std::make_tuple(m, ref_m, "DIMENSION_LIST")}) {
    const hid_t a = H5Aopen(ours, attr, H5P_DEFAULT), b = H5Aopen(theirs, attr, H5P_DEFAULT);
    const hid_t ta = H5Aget_type(a), tb = H5Aget_type(b);
    EXPECT_GT(H5Tequal(ta, tb), 0) << attr;
    EXPECT_EQ(H5Tget_size(ta), H5Tget_size(tb)) << attr;
    H5Tclose(ta), H5Tclose(tb), H5Aclose(a), H5Aclose(b);
  }
  for (hid_t d : {time, k, m, grown, ref_time, ref_m}) H5Dclose(d);
  H5Fclose(f), H5Fclose(ref);
}

TEST_F(H5File, EmptyScalesRoundTrip) {
  // A run without events or recorded steps still writes its groups, with zero-length dimensions.
  const std::string path = file("empty.h5");
  {
    H5Writer w(path);
    w.writeScale("events", "event", std::vector<std::int64_t>{}, "1", "event index");
    w.writeSeries("events", "t", "event", std::vector<double>{}, "s", "event time");
    w.createAppendableScale("steps", "step", H5Numeric::Int64, "1", "step index");
    w.createAppendableSeries("steps", "h", "step", H5Numeric::Float64, "s", "step size");
    w.appendSeries("steps", "step", std::vector<std::int64_t>{});
    w.commit();
  }
  H5Reader r(path);
  EXPECT_TRUE(r.readIntSeries("events/event").empty());
  EXPECT_TRUE(r.readSeries("events/t").empty());
  EXPECT_TRUE(r.readSeries("steps/h").empty());
  EXPECT_EQ(r.scaleName("steps/h", 0), "step");
}

TEST_F(H5File, UtfEightStringAttributeRoundTrips) {
  const std::string path = file("s.h5"), beta = "\xce\xb2 (gimbal)";
  {
    H5Writer w(path);
    w.setStringAttr("/", "label", beta);
    w.commit();
  }
  EXPECT_EQ(H5Reader(path).stringAttr("/", "label"), beta);
}

TEST_F(H5File, ReadsVariableLengthStringAttributes) {
  // h5py and h5netcdf write str attributes as variable-length strings; the reader takes both forms.
  const std::string path = file("vlen.h5"), value = "written by h5py \xce\xb2";
  {
    H5Writer w(path);
    w.commit();
  }
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t type = H5Tcopy(H5T_C_S1), space = H5Screate(H5S_SCALAR);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t a = H5Acreate2(f, "title", type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = value.c_str();
  ASSERT_GE(H5Awrite(a, type, &p), 0);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
  EXPECT_EQ(H5Reader(path).stringAttr("/", "title"), value);
}

TEST_F(H5File, AppendedChunksReadBackInOrder) {
  // Chunk of 4 with pieces of 3, 5, 0, 1, 7: appends that start and end inside and across chunks.
  const std::string path = file("append.h5");
  std::vector<double> t_all;
  std::vector<std::int8_t> flag_all;
  {
    H5Writer w(path);
    w.createAppendableScale("trajectory", "time", H5Numeric::Float64, "s", "flight time", 4);
    w.createAppendableSeries("trajectory", "is_event_sample", "time", H5Numeric::Int8, "1", "event sample",
                             4);
    int k = 0;
    for (std::size_t piece : {3, 5, 0, 1, 7}) {
      std::vector<double> t;
      std::vector<std::int8_t> flag;
      for (std::size_t i = 0; i < piece; ++i, ++k) {
        t.push_back(0.01 * k);
        flag.push_back(static_cast<std::int8_t>(k % 3 == 0));
      }
      w.appendSeries("trajectory", "time", t);
      w.appendSeries("trajectory", "is_event_sample", flag);
      t_all.insert(t_all.end(), t.begin(), t.end());
      flag_all.insert(flag_all.end(), flag.begin(), flag.end());
    }
    w.writeSeries("trajectory", "beta", "time", std::vector<double>(t_all.size(), 0.5), "rad",
                  "gimbal angle");
    w.commit();
  }
  H5Reader r(path);
  EXPECT_TRUE(sameBits(r.readSeries("trajectory/time"), t_all));
  EXPECT_EQ(r.readIntSeries("trajectory/is_event_sample"),
            std::vector<std::int64_t>(flag_all.begin(), flag_all.end()));
  EXPECT_EQ(r.scaleName("trajectory/is_event_sample", 0), "time");
  EXPECT_EQ(t_all.size(), 16u);
}

TEST_F(H5File, CommitRefusesSeriesOutOfStepWithScale) {
  const std::string path = file("short.h5");
  H5Writer w(path);
  w.createAppendableScale("trajectory", "time", H5Numeric::Float64, "s", "flight time");
  w.createAppendableSeries("trajectory", "beta", "time", H5Numeric::Float64, "rad", "gimbal angle");
  w.appendSeries("trajectory", "time", {0.0, 0.1});
  w.appendSeries("trajectory", "beta", {0.0});
  EXPECT_EQ(errorOf([&] { w.commit(); }),
            path + ": /trajectory/beta: axis 0 has 1 values but scale /trajectory/time has 2");
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(H5File, AbandonedWriterLeavesNoFile) {
  const std::string path = file("abandoned.h5");
  {
    H5Writer w(path);
    w.writeScale("trajectory", "time", {0.0, 1.0}, "s", "flight time");
    EXPECT_EQ(w.tempPath().rfind(path + ".tmp." + std::to_string(::getpid()) + ".", 0), 0u);  // .tmp.PID.N
    EXPECT_TRUE(fs::exists(w.tempPath()));  // the data go to the temporary name ...
    EXPECT_FALSE(fs::exists(path));         // ... never to the requested one before commit
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(H5File, ExceptionMidwayLeavesNoFile) {
  const std::string path = file("failed.h5");
  EXPECT_THROW(
      {
        H5Writer w(path);
        w.writeScale("trajectory", "time", {0.0, 1.0}, "s", "flight time");
        throw std::runtime_error("integration failed");  // stands for a solver failure mid-run
      },
      std::runtime_error);
  EXPECT_EQ(entries(), 0u);
}

TEST_F(H5File, AbandonedRewriteKeepsPreviousFile) {
  const std::string path = file("run.h5");
  auto writeTitle = [&](const std::string& title, bool commit) {
    H5Writer w(path);
    w.setStringAttr("/", "title", title);
    if (commit) w.commit();
  };
  writeTitle("first", true);
  writeTitle("second", false);
  EXPECT_EQ(H5Reader(path).stringAttr("/", "title"), "first");
  writeTitle("third", true);
  EXPECT_EQ(H5Reader(path).stringAttr("/", "title"), "third");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(H5File, UnwritableDirectoryIsClearError) {
  const std::string missing = file("no/such/dir/run.h5");
  const std::string msg = errorOf([&] { H5Writer w(missing); });
  const std::string prefix = missing + ": cannot create temporary file " + missing + ".tmp." +
                             std::to_string(::getpid()) + ".",
                    suffix = ": No such file or directory";
  EXPECT_EQ(msg.rfind(prefix, 0), 0u) << msg;
  EXPECT_EQ(msg.substr(msg.size() - suffix.size()), suffix) << msg;
  // /proc refuses new files even to root, for whom permission bits would not.
  const std::string proc = "/proc/lvsim_run.h5";
  EXPECT_NE(errorOf([&] { H5Writer w(proc); }).find(proc + ": cannot create temporary file"),
            std::string::npos);
}

TEST_F(H5File, RejectsBadWritesWithClearMessages) {
  const std::string path = file("bad.h5");
  H5Writer w(path);
  w.writeScale("trajectory", "time", {0.0, 1.0, 2.0}, "s", "flight time");
  w.writeSeries("trajectory", "beta", "time", {0.0, 0.1, 0.2}, "rad", "gimbal angle");
  const std::string p = path + ": ";
  EXPECT_EQ(errorOf([&] {
              w.writeSeries("trajectory", "phi", "time", {0.0, 1.0}, "rad", "attitude");
            }),
            p + "/trajectory/phi: has 2 values but scale /trajectory/time has 3");
  EXPECT_EQ(errorOf([&] {
              w.writeSeries("trajectory", "phi", "t", {0.0}, "rad", "attitude");
            }).rfind(p + "/trajectory/t: no such scale", 0),
            0u);
  EXPECT_EQ(errorOf([&] {
              w.writeSeries("trajectory", "phi", "beta", {0.0, 1.0, 2.0}, "rad", "attitude");
            }),
            p + "/trajectory/beta: is not a dimension scale");
  EXPECT_EQ(errorOf([&] {
              w.write2D("trajectory", "m", {"time", "time"}, {1.0}, "1", "matrix");
            }),
            p + "/trajectory/m: has 1 values but scales /trajectory/time x /trajectory/time need 3 x 3");
  EXPECT_EQ(errorOf([&] { w.writeScale("steps", "t", {0.0}, "seconds", "step time"); }),
            p + "/steps/t: units 'seconds' would be decoded as a time type; use \"s\"");
  EXPECT_EQ(errorOf([&] { w.writeScale("steps", "t", {0.0}, "s since launch", "step time"); }),
            p + "/steps/t: units 's since launch' would be decoded as a time type; use \"s\"");
  EXPECT_EQ(errorOf([&] { w.writeScale("steps", "t", {0.0}, "", "step time"); }),
            p + "/steps/t: units must not be empty (\"1\" if dimensionless)");
  EXPECT_EQ(errorOf([&] { w.writeScale("steps", "t", {0.0}, "s", ""); }),
            p + "/steps/t: long_name must not be empty");
  EXPECT_EQ(errorOf([&] { w.writeScale("steps", "a/b", {0.0}, "s", "x"); }),
            p + "/steps: invalid dataset name 'a/b' (empty, '.' or contains '/')");
  EXPECT_EQ(errorOf([&] {
              w.writeScale("trajectory", "time", {0.0}, "s", "again");
            }).rfind(p + "/trajectory/time: already exists", 0),
            0u);
  EXPECT_EQ(errorOf([&] { w.appendSeries("trajectory", "beta", {0.3}); }),
            p + "/trajectory/beta: is not appendable (create it with createAppendable*)");
  EXPECT_EQ(errorOf([&] { w.appendSeries("trajectory", "beta", std::vector<std::int32_t>{1}); }),
            p + "/trajectory/beta: cannot append values of another element type than the dataset's");
  EXPECT_EQ(errorOf([&] { w.setStringAttr("trajectory/time", "NAME", "x"); }),
            p + "/trajectory/time: attribute name 'NAME' is empty or reserved for dimension scales");
  EXPECT_EQ(errorOf([&] {
              w.setDoubleAttr("nowhere", "x", 1.0);
            }).rfind(p + "/nowhere: no such group or dataset", 0),
            0u);
  EXPECT_EQ(errorOf([&] {
              w.group("trajectory/beta/sub");
            }).rfind(p + "/trajectory/beta: exists and is not a group", 0),
            0u);
  w.commit();
  EXPECT_EQ(errorOf([&] { w.group("late"); }), p + "writer already committed");
  EXPECT_EQ(errorOf([&] { w.commit(); }), p + "writer already committed");
}

TEST_F(H5File, ReaderErrorsNameFileAndObject) {
  const std::string path = file("r.h5");
  {
    H5Writer w(path);
    w.writeScale("diagnostics", "time_diag", {0.0, 1.0}, "s", "diagnostic time");
    w.write2D("diagnostics", "eig_re", {"time_diag", "time_diag"}, {1, 2, 3, 4}, "1/s", "eigenvalue");
    w.setDoubleArrayAttr("/", "pair", {1.0, 2.0});
    w.commit();
  }
  H5Reader r(path);
  const std::string p = path + ": ";
  EXPECT_EQ(errorOf([&] { r.readSeries("diagnostics/eig_re"); }),
            p + "/diagnostics/eig_re: expected a 1-D dataset, found rank 2");
  EXPECT_EQ(errorOf([&] { r.read2D("diagnostics/time_diag"); }),
            p + "/diagnostics/time_diag: expected a 2-D dataset, found rank 1");
  EXPECT_EQ(errorOf([&] { r.readIntSeries("diagnostics/time_diag"); }),
            p + "/diagnostics/time_diag: is not an integer dataset");
  EXPECT_EQ(
      errorOf([&] { r.readSeries("trajectory/beta"); }).rfind(p + "/trajectory/beta: no such dataset", 0),
      0u);
  EXPECT_EQ(errorOf([&] { r.datasets("trajectory"); }).rfind(p + "/trajectory: no such group", 0), 0u);
  EXPECT_EQ(errorOf([&] {
              r.stringAttr("diagnostics/eig_re", "title");
            }).rfind(p + "/diagnostics/eig_re: no attribute 'title'", 0),
            0u);
  EXPECT_EQ(errorOf([&] { r.doubleAttr("diagnostics/eig_re", "units"); }),
            p + "/diagnostics/eig_re: attribute 'units' is not numeric");
  EXPECT_EQ(errorOf([&] { r.stringAttr("/", "pair"); }), p + "/: attribute 'pair' is not a string");
  EXPECT_EQ(errorOf([&] { r.doubleAttr("/", "pair"); }),
            p + "/: attribute 'pair' has 2 values, expected one");
  EXPECT_EQ(errorOf([&] { r.scaleName("diagnostics/eig_re", 2); }), p + "/diagnostics/eig_re: has no axis 2");
  EXPECT_THROW(r.readSeries("nowhere"), InputError);

  const std::string text = file("notes.txt"), none = file("none.h5");
  std::ofstream(text) << "not hdf5\n";
  EXPECT_EQ(errorOf([&] { H5Reader bad(text); }), text + ": not an HDF5 file");
  EXPECT_EQ(errorOf([&] { H5Reader bad(none); }), none + ": cannot read file: No such file or directory");
}

// A run-like file for tests/cli/check_h5_python.sh, which opens it with h5py and xarray. Written to
// $LVSIM_H5_SAMPLE when set, else to a temporary file that is checked here and removed.
TEST(H5Sample, WritesSampleFile) {
  const char* env = std::getenv("LVSIM_H5_SAMPLE");
  const std::string path =
      env != nullptr
          ? env
          : (fs::temp_directory_path() / ("lvsim_h5_sample." + std::to_string(::getpid()) + ".h5")).string();
  const std::size_t n = 1001, nsteps = 40;
  {
    H5Writer w(path);
    w.setStringAttr("/", "title", "lvsim HDF5 writer sample");
    w.setStringAttr("/", "source", "lvsim test_h5file");
    w.setStringAttr("/", "integrator", "rkg");
    w.setStringAttr("/", "Conventions", "CF-1.8");
    w.setStringAttr("/", "status", "complete");
    w.setStringAttr("/", "config_json", "{\"t_final\": 10.0}");
    w.setDoubleArrayAttr("/", "gain_schedule_times", {20.0, 40.0, 60.0});

    // Trajectory appended in pieces, as the integrator's observer will.
    w.createAppendableScale("trajectory", "time", H5Numeric::Float64, "s", "flight time", 256);
    w.createAppendableSeries("trajectory", "beta", "time", H5Numeric::Float64, "rad", "engine gimbal angle",
                             256);
    w.createAppendableSeries("trajectory", "gimbal_mode", "time", H5Numeric::Int8, "1", "gimbal mode", 256);
    w.setInt8ArrayAttr("trajectory/gimbal_mode", "flag_values", {0, 1, -1});
    w.setStringAttr("trajectory/gimbal_mode", "flag_meanings", "free stuck_pos stuck_neg");
    const double beta_max = 5.15 * M_PI / 180.0;
    for (std::size_t k0 = 0; k0 < n; k0 += 300) {
      std::vector<double> t, beta;
      std::vector<std::int8_t> mode;
      for (std::size_t k = k0; k < std::min(n, k0 + 300); ++k) {
        t.push_back(0.01 * static_cast<double>(k));
        beta.push_back(std::clamp(0.12 * std::sin(1.3 * t.back()), -beta_max, beta_max));
        mode.push_back(static_cast<std::int8_t>(beta.back() == beta_max    ? 1
                                                : beta.back() == -beta_max ? -1
                                                                           : 0));
      }
      w.appendSeries("trajectory", "time", t);
      w.appendSeries("trajectory", "beta", beta);
      w.appendSeries("trajectory", "gimbal_mode", mode);
    }
    std::vector<double> phi(n), eta1(n);
    for (std::size_t k = 0; k < n; ++k) {
      phi[k] = 1e-3 * std::cos(0.5 * 0.01 * k);
      eta1[k] = 1e-4 * std::sin(12.0 * 0.01 * k);
    }
    w.writeSeries("trajectory", "phi", "time", phi, "rad", "pitch attitude");
    w.writeSeries("trajectory", "eta1", "time", eta1, "m", "first bending mode generalized coordinate");

    std::vector<std::int64_t> step(nsteps), nfe(nsteps);
    std::vector<double> ts(nsteps), h(nsteps, 0.25);
    std::vector<std::int32_t> order(nsteps, 4);
    for (std::size_t i = 0; i < nsteps; ++i) {
      step[i] = static_cast<std::int64_t>(i);
      ts[i] = 0.25 * i;
      nfe[i] = 4 * static_cast<std::int64_t>(i + 1);
    }
    w.writeScale("steps", "step", step, "1", "step index");
    w.writeSeries("steps", "t", "step", ts, "s", "time at step start");
    w.writeSeries("steps", "h", "step", h, "s", "step size");
    w.writeSeries("steps", "order", "step", order, "1", "method order");
    w.writeSeries("steps", "nfe_cum", "step", nfe, "1", "cumulative right-hand-side evaluations");

    w.writeScale("events", "event", std::vector<std::int64_t>{0, 1, 2}, "1", "event index");
    w.writeSeries("events", "t", "event", {1.05, 3.42, 5.88}, "s", "event time");
    w.writeSeries("events", "direction", "event", std::vector<std::int8_t>{1, -1, 1}, "1", "root direction");
    w.writeSeries("events", "beta_dot_before", "event", {0.3, -0.2, 0.25}, "rad/s",
                  "gimbal rate before event");

    w.writeScale("solver", "segment", std::vector<std::int64_t>{0}, "1", "integration segment");
    w.writeSeries("solver", "nst", "segment", std::vector<std::int64_t>{40}, "1", "steps in segment");
    w.setIntAttr("solver", "n_reinit", 0);
    w.setDoubleAttr("solver", "wall_time_s", 0.012);

    w.writeScale("diagnostics", "time_diag", {0.0, 5.0, 10.0}, "s", "diagnostic time");
    w.writeScale("diagnostics", "mode", std::vector<std::int64_t>{1, 2, 3, 4}, "1", "mode index");
    std::vector<double> eig_re(12), eig_im(12);
    for (std::size_t i = 0; i < 12; ++i) {
      eig_re[i] = -0.01 * (1.0 + i);
      eig_im[i] = 2.0 * M_PI * (1.0 + i % 4);
    }
    w.write2D("diagnostics", "eig_re", {"time_diag", "mode"}, eig_re, "1/s", "eigenvalue real part");
    w.write2D("diagnostics", "eig_im", {"time_diag", "mode"}, eig_im, "rad/s", "eigenvalue imaginary part");
    w.commit();
  }
  H5Reader r(path);
  EXPECT_EQ(r.groups(), (std::vector<std::string>{"diagnostics", "events", "solver", "steps", "trajectory"}));
  EXPECT_EQ(r.readSeries("trajectory/time").size(), n);
  EXPECT_EQ(r.readSeries("trajectory/beta").size(), n);
  EXPECT_EQ(r.readSeries("trajectory/time").back(), 0.01 * (n - 1));
  EXPECT_EQ(r.stringAttr("/", "status"), "complete");
  if (env == nullptr) fs::remove(path);
}

#include "lvsim/sim/integrator.hpp"

#include <map>
#include <stdexcept>

namespace lvsim {

namespace {

class CvodeAlgorithm : public Integrator {
 public:
  explicit CvodeAlgorithm(CvodeOptions o) : o_(std::move(o)) {}
  std::string name() const override { return o_.method == CvodeMethod::bdf ? "cvode-bdf" : "cvode-adams"; }
  Solution solve(HybridOde& m, const Eigen::VectorXd& y0, const DriverOptions& d, Observer* obs) override {
    return runHybridCvode(m, y0, o_, d, obs);
  }

 private:
  CvodeOptions o_;
};

class ArkodeAlgorithm : public Integrator {
 public:
  explicit ArkodeAlgorithm(ArkodeOptions o) : o_(std::move(o)) {}
  std::string name() const override { return "arkode:" + o_.table; }
  Solution solve(HybridOde& m, const Eigen::VectorXd& y0, const DriverOptions& d, Observer* obs) override {
    return runHybridArkode(m, y0, o_, d, obs);
  }

 private:
  ArkodeOptions o_;
};

// The fixed-step path takes its span, output grid and guard from the driver settings.
class RkgAlgorithm : public Integrator {
 public:
  explicit RkgAlgorithm(RkgOptions o) : o_(std::move(o)) {}
  std::string name() const override { return "rkg"; }
  Solution solve(HybridOde& m, const Eigen::VectorXd& y0, const DriverOptions& d, Observer* obs) override {
    validateDriver(d);
    RkgOptions o = o_;
    o.t_end = d.t_final;
    o.output_dt = d.sample_steps ? 0.0 : d.dt_out;  // 0: a sample every step
    o.guard = guardOf(d);
    return runHybridRkg(m, d.t0, y0, o, obs);
  }

 private:
  RkgOptions o_;
};

std::map<std::string, IntegratorFactory>& registry() {
  static std::map<std::string, IntegratorFactory> r;
  return r;
}

const char* const kArkodePrefix = "arkode:";

bool builtIn(const std::string& name) {
  return name == "cvode-bdf" || name == "cvode-adams" || name == "rkg" || name.rfind(kArkodePrefix, 0) == 0;
}

std::string knownList() {
  std::string s;
  for (const std::string& n : integratorNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const IntegratorSettings& s) {
  if (name == "cvode-bdf" || name == "cvode-adams") {
    CvodeOptions o = s.cvode;
    o.method = name == "cvode-bdf" ? CvodeMethod::bdf : CvodeMethod::adams;
    return std::make_unique<CvodeAlgorithm>(o);
  }
  if (name.rfind(kArkodePrefix, 0) == 0) {
    ArkodeOptions o = s.arkode;
    o.table = name.substr(std::string(kArkodePrefix).size());
    if (!findArkodeTable(o.table))
      throw std::invalid_argument("unknown ARKODE table '" + o.table + "' (known: " + arkodeTableList() + ")");
    return std::make_unique<ArkodeAlgorithm>(o);
  }
  if (name == "rkg") return std::make_unique<RkgAlgorithm>(s.rkg);
  const auto it = registry().find(name);
  if (it == registry().end()) throw std::invalid_argument("unknown integrator '" + name + "' (known: " + knownList() + ")");
  return it->second(name, s);
}

void registerIntegrator(const std::string& name, IntegratorFactory factory) {
  if (name.empty() || builtIn(name)) throw std::invalid_argument("cannot register integrator '" + name + "': built-in name");
  if (!factory) throw std::invalid_argument("cannot register integrator '" + name + "': no factory");
  registry()[name] = std::move(factory);
}

std::vector<std::string> integratorNames() {
  std::vector<std::string> n{"cvode-bdf", "cvode-adams", "arkode:TABLE", "rkg"};
  for (const auto& [k, f] : registry()) n.push_back(k);
  return n;
}

}  // namespace lvsim

#include "lvsim/cli/cmd_data.hpp"

#include <iostream>
#include <memory>

#include "lvsim/cli/verbosity.hpp"
#include "lvsim/io/coefficient_file.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/vehicle_toml.hpp"

namespace lvsim {

namespace {

struct DataArgs {
  std::string vehicle, output, listing, variant = "resolved";
  int threads = 0;  // 0: the machine's cores
};

int runData(const DataArgs& a, int argc, char** argv) {
  try {
    const VehicleDescription v = readVehicleToml(a.vehicle);
    const Variant variant = a.variant == "1967-literal" ? Variant::Literal1967 : Variant::Resolved;
    DataProgramResult r;
    try {
      DataProgramOptions o;
      o.threads = a.threads;
      r = runDataProgram(v, variant, o);
      if (!r.cascade_error.empty()) throw std::domain_error(r.cascade_error);  // the listing needs it
    } catch (const std::domain_error& e) {
      throw InputError(a.vehicle, "", 0, e.what());
    }
    std::vector<std::string> inputs = {a.vehicle};
    for (const std::string& f : vehicleTableFiles(a.vehicle)) inputs.push_back(f);
    const ProvenanceAttrs prov = makeProvenance(argc, argv, inputs);
    writeDataProgramH5(a.output, r, prov, coefficientContentHash(a.vehicle, variant));
    if (!a.listing.empty()) writeDataProgramListing(a.listing, r, prov);
    if (verbosity() == Verbosity::verbose)
      for (const std::string& p : r.placeholders) std::cerr << "lvsim data:   placeholder: " << p << "\n";
    if (verbosity() != Verbosity::quiet)
      std::cout << "lvsim data: " << r.points.size() << " time nodes, " << r.placeholders.size()
                << " placeholder inputs -> " << a.output << "\n";
    return 0;
  } catch (const std::exception& e) {  // InputError 2, OutputError 4 (errors.hpp)
    std::cerr << "lvsim data: " << e.what() << "\n";
    return exitCodeOf(e);
  }
}

}  // namespace

void addDataCommand(CLI::App& app, int argc, char** argv) {
  auto args = std::make_shared<DataArgs>();
  CLI::App* sub = app.add_subcommand("data", "Data Program: every Section 2 and Appendix B coefficient versus time");
  sub->add_option("vehicle", args->vehicle, "vehicle description (TOML)")->required();  // the reader reports a missing file in one line
  sub->add_option("-o,--output", args->output, "HDF5 output file")->required();
  sub->add_option("--listing", args->listing, "also write a plain-text listing");
  sub->add_option("--variant", args->variant, "model variant")->check(CLI::IsMember({"resolved", "1967-literal"}));
  sub->add_option("-j,--threads", args->threads, "nodes computed in parallel (default: the machine's cores)")
      ->check(CLI::PositiveNumber);
  sub->callback([args, argc, argv]() {
    const int rc = runData(*args, argc, argv);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lvsim

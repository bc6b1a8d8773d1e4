#include "cli/cmd_data.hpp"

#include <iostream>
#include <memory>

#include "cli/provenance.hpp"
#include "io/coefficient_file.hpp"
#include "io/errors.hpp"
#include "io/vehicle_toml.hpp"

namespace lvsim {

namespace {

struct DataArgs {
  std::string vehicle, output, listing, variant = "resolved";
  int threads = 0;  // <= 0: the machine's cores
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
    } catch (const std::domain_error& e) {
      throw InputError(a.vehicle, "", 0, e.what());
    }
    const ProvenanceAttrs prov = makeProvenance(argc, argv, {a.vehicle});
    writeDataProgramH5(a.output, r, prov, coefficientContentHash(a.vehicle, variant));
    if (!a.listing.empty()) writeDataProgramListing(a.listing, r, prov);
    std::cout << "lvsim data: " << r.points.size() << " time nodes, " << r.placeholders.size()
              << " placeholder inputs -> " << a.output << "\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "lvsim data: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lvsim data: " << e.what() << "\n";
    return 1;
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

#pragma once
// Output of the Data Program: an HDF5 file (one group per table set, time as a dimension scale)
// and a plain-text listing in the spirit of the 1967 printout.
#include <cstdio>
#include <map>
#include <string>

#include "lvsim/model/data_program.hpp"

namespace lvsim {

// Attributes written on the file root of every output (version, git commit, command line, the full
// input text, library versions ...): assembled by the command line, written verbatim.
using ProvenanceAttrs = std::map<std::string, std::string>;

// Dataset name of one Section 2 field: "G_tl_1", "Gbar_sl_12", "U_t".
std::string fieldName(const char* name, int i, int k);

// Version of the Data Program file's layout (a coefficient file, io/coefficient_file.hpp): a reader
// refuses any other. Raise it with any change of what readCoefficientFile reads.
constexpr int kCoefficientSchemaVersion = 1;

// Every stored number of a cascade set as f(dataset name, units, long name, get), in the file's
// order: the used K067..K163, C_ji, Q1..Q9, cond_A_se (the writer and the reader). get(k) is the
// column's value in a CascadeCoefficients k (a reference, const if k is): the names are made once
// per column, not once per node.
template <class F>
void visitCascadeColumns(F&& f) {
  char buf[16];
  for (int n = 67; n <= 163; ++n) {
    if (!cascadeKUsed(n)) continue;
    std::snprintf(buf, sizeof buf, "K%03d", n);
    f(buf, cascadeKUnits(n), "cascade coefficient K" + std::to_string(n) + " (Appendix B)",
      [n](auto& k) -> auto& { return k.K[n]; });
  }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      f("C_" + std::to_string(j + 1) + std::to_string(i + 1), "1", "cascade coefficient C_ji (slosh row j, mode i; B.30)",
        [j, i](auto& k) -> auto& { return k.C(j, i); });
  for (int n = 1; n <= 9; ++n)
    f("Q" + std::to_string(n), "1", "cascade coefficient Q (B.29, column-major)", [n](auto& k) -> auto& { return k.Q[n]; });
  f("cond_A_se", "1", "2-norm condition number of the slosh-station pivot A_se", [](auto& k) -> auto& { return k.cond_A_se; });
}

// content_hash: coefficientContentHash of the inputs (io/coefficient_file.hpp), with which the
// file is a coefficient file `lvsim run` reads.
void writeDataProgramH5(const std::string& path, const DataProgramResult& r, const ProvenanceAttrs& prov,
                        const std::string& content_hash);
void writeDataProgramListing(const std::string& path, const DataProgramResult& r, const ProvenanceAttrs& prov);

}  // namespace lvsim

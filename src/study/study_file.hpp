#pragma once
// The files of `lvsim study` (docs/study-format.md): the study TOML, the per-run result files of
// DIR/runs/ (resume), and the study HDF5 file (schema in docs/study-format.md, "The study file").
#include <string>
#include <vector>

#include "lvsim/io/data_output.hpp"  // ProvenanceAttrs
#include "lvsim/study/study.hpp"

namespace lvsim {

// Reads a study file of `kind`. Throws InputError (file: key: what) on a missing, unknown, empty or
// malformed key, a case that does not read, or a `kind` other than the one asked for.
StudySpec readStudy(const std::string& file, const std::string& kind);

// Everything the study's results depend on, as text (the study file's settings and the case's
// resolved configuration): DIR/study-settings.txt, which a restart must find unchanged.
std::string studyFingerprint(const StudySpec& spec);

// DIR/runs/<runKey>.h5, one small file per finished run (attributes only), written by temporary
// file + rename, so a killed study leaves only complete files.
class H5StudyStore : public StudyStore {
 public:
  explicit H5StudyStore(std::string dir);
  bool load(const StudyMethod& m, StudyRunResult& out) override;
  void save(const StudyMethod& m, const StudyRunResult& r) override;

 private:
  std::string path(const StudyMethod& m) const;
  std::string dir_;
};

// The study file (temporary file + rename). `skipped`: inapplicable grid cells left out.
void writeStudyH5(const std::string& path, const StudySpec& spec, const std::vector<StudyMethod>& runs,
                  const std::vector<StudyRunResult>& results, const ReferenceSummary& ref, std::size_t skipped,
                  const ProvenanceAttrs& prov);

}  // namespace lvsim

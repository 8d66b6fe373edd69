// The Table II variants and the paper's rows.
#include "dart/core/error.h"
#include "dart/generator_eval/protocol.h"

namespace dart::generator_eval {

const std::vector<std::string>& VariantNames() {
  static const std::vector<std::string> names = {"dual", "dual_no_unmask", "flat"};
  return names;
}

generator::GeneratorOptions VariantOptions(const std::string& name,
                                           const generator::GeneratorOptions& base) {
  generator::GeneratorOptions o = base;
  if (name == "dual") {
    o.model.architecture = generator::Architecture::kDual;
  } else if (name == "dual_no_unmask") {
    o.model.architecture = generator::Architecture::kDual;
    o.diffusion.unmask_prob = 0.0;
  } else if (name == "flat") {
    o.model.architecture = generator::Architecture::kFlat;
  } else {
    const std::string near = NearestName(name, VariantNames());
    Fail("generator protocol: unknown variant '{}'{} (variants: dual, dual_no_unmask, flat)", name,
         near.empty() ? "" : fmt::format(", did you mean '{}'?", near));
  }
  return o;
}

const std::vector<PaperRow>& PaperTableII() {
  // humanoid_dart.tex, Table "Motion generator ablations on 20 novel goals".
  static const std::vector<PaperRow> rows = {
      {"dual", "dual-branch (paper)", 0.115, 1.00, 0.68, 4.70, 0.26},
      {"dual_no_unmask", "dual, no unmasking (paper)", 0.121, 1.00, 0.58, 6.30, 0.32},
      {"flat", "single-branch (paper)", 0.316, 0.25, 0.34, 13.96, 0.42},
  };
  return rows;
}

}  // namespace dart::generator_eval

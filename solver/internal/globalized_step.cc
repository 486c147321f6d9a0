#include "sailtraj/solver/internal/globalized_step.h"

#include "sailtraj/solver/internal/dogleg_step.h"
#include "sailtraj/solver/internal/line_search_step.h"

namespace sailtraj::internal {

std::unique_ptr<GlobalizedStep> CreateGlobalizedStep(const GaussNewtonOptions& options) {
  if (options.globalization == Globalization::kDogleg && options.use_line_search) {
    return std::make_unique<DoglegStep>(options);
  }
  return std::make_unique<LineSearchStep>(options);
}

}  // namespace sailtraj::internal

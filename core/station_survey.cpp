#include "core/station_survey.hpp"

namespace mwd {

const char* to_string(CorrectionModel m) noexcept {
  switch (m) {
    case CorrectionModel::none: return "none";
    case CorrectionModel::polynomial: return "polynomial";
    case CorrectionModel::vector: return "vector";
    case CorrectionModel::vector_polynomial: return "vector+polynomial";
  }
  return "unknown";
}

const char* to_string(SurveyTrigger t) noexcept {
  switch (t) {
    case SurveyTrigger::still: return "still";
    case SurveyTrigger::command: return "command";
  }
  return "unknown";
}

}  // namespace mwd

#include "web/survey_table.hpp"

#include <sstream>

#include "survey_log/survey_record.hpp"
#include "text/json_writer.hpp"

namespace mwd::web {

std::string_view survey_member(std::string_view line) noexcept {
  // mwdd writes the record as the last member: ..."survey":{...}} (STATION
  // may follow it with "replay":true).
  constexpr std::string_view key = "\"survey\":{";
  const std::size_t at = line.find(key);
  if (at == std::string_view::npos) return {};
  const std::size_t begin = at + key.size() - 1;
  // The record holds no braces inside strings (its strings are fixed words
  // and timestamps), so counting them finds its end.
  int depth = 0;
  for (std::size_t i = begin; i < line.size(); ++i) {
    if (line[i] == '{')
      ++depth;
    else if (line[i] == '}' && --depth == 0)
      return line.substr(begin, i - begin + 1);
  }
  return {};
}

SurveyTable::SurveyTable(survey_log::WellpathSettings wellpath, std::size_t page_rows)
    : wellpath_(wellpath), page_rows_(page_rows) {}

SurveyTable::Add SurveyTable::add(std::string_view record) {
  survey_log::SurveyLineParse p = survey_log::parse_survey_line(record);
  if (!p.survey) {
    ++bad_;
    return Add::bad;
  }
  if (!surveys_.empty() && p.survey->id <= surveys_.back().id) return Add::known;
  surveys_.push_back(*p.survey);
  records_.emplace_back(record);
  dirty_ = true;
  return Add::added;
}

void SurveyTable::clear() {
  surveys_.clear();
  records_.clear();
  dirty_ = true;
}

const std::string& SurveyTable::message() {
  if (!dirty_) return message_;
  const auto path = survey_log::survey_wellpath(surveys_, wellpath_);
  const bool feet = wellpath_.units == survey_log::LengthUnit::foot;
  message_.clear();
  text::JsonWriter w(message_);
  w.begin().field("class", "SURVEY_TABLE").field("units", feet ? "ft" : "m");
  w.field("north", wellpath_.north == survey_log::NorthReference::grid_north ? "grid" : "true");
  w.field("vs_azimuth_deg", wellpath_.vs_azimuth_deg, 2).field("dls_course", feet ? "100ft" : "30m");
  w.field("total", surveys_.size()).array("rows");
  const std::size_t first = surveys_.size() > page_rows_ ? surveys_.size() - page_rows_ : 0;
  for (std::size_t i = first; i < surveys_.size(); ++i) {
    w.begin().raw_field("survey", records_[i]);
    if (path[i]) {
      const WellpathPoint& p = *path[i];
      w.object("wellpath").field("md", p.md, 2).field("tvd", p.tvd, 2).field("north", p.north, 2);
      w.field("east", p.east, 2).field("vs", p.vertical_section, 2).field("dls", p.dls_deg_per_course, 2).end();
    } else {
      w.null_field("wellpath");
    }
    w.end();
  }
  w.end_array().end().finish();
  dirty_ = false;
  return message_;
}

std::string SurveyTable::csv() const {
  std::ostringstream out;
  survey_log::write_surveys_csv(out, surveys_, wellpath_);
  return out.str();
}

}  // namespace mwd::web

// The one validation path of user input: every mission field, keyword argument, command-line
// flag and study sweep value is checked here, against one table, with one message.
//
// A field is named by its canonical name, the mission file's dotted path
// ("parking_orbit.perigee_altitude_km"); a keyword argument or a flag that sets the same field
// names it by its keyword (the path's last part, "perigee_altitude_km"; "--perigee-altitude-km"
// on the command line). A few entries are not mission fields but design arguments (guess,
// arrival_phase, window, stop_after_perigee) or the mass budget's a0; they are in the table so
// that every entry checks them alike.
//
// The value arrives as JSON (a mission file's value; a Python object or a flag's text is first
// turned into JSON) with the text to quote: as the user typed it (JSON text, Python repr or the
// flag's text). A bad value is a FieldError whose message is, for every entry:
//   "<name>: value <as typed> is outside [<lo>, <hi>] <unit>"
//   "<name>: value <as typed> is not one of <a>, <b>"
//   "<name>: expected a number|an integer|true or false|a string, got <as typed>"
// (ranges printed shortest-round-trip, "(" / ")" for open ends).
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sailtraj {

struct Mission;

enum class FieldKind { kNumber, kInteger, kBool, kChoice, kText };

struct FieldSpec {
  std::string name;     // canonical: the mission file's dotted path
  std::string keyword;  // the keyword argument / flag stem naming it ("" : the path's last part)
  FieldKind kind = FieldKind::kNumber;
  double lo = 0, hi = 0;  // kNumber, kInteger: the allowed range
  bool lo_open = false, hi_open = false;
  std::string unit;                  // quoted after the range ("km"; "" for none)
  std::vector<std::string> choices;  // kChoice
  bool in_mission = true;            // a field of sailtraj.mission.v1 (false: keyword/flag only)

  const std::string& Keyword() const { return keyword; }
  // "[100, 1e+06] km", "[0, 1)", "one of a, b", "true or false".
  std::string AllowedText() const;
};

// A bad value. wrong_type(): the value has the wrong type (TypeError in Python), else its
// value is outside what the field allows (ValueError).
class FieldError : public std::invalid_argument {
 public:
  FieldError(const std::string& message, bool wrong_type)
      : std::invalid_argument(message), wrong_type_(wrong_type) {}
  bool wrong_type() const { return wrong_type_; }

 private:
  bool wrong_type_;
};

// The table: every field, in the mission file's order.
const std::vector<FieldSpec>& FieldTable();
// The entry of a canonical name ("solver.max_iterations"), nullptr when there is none.
const FieldSpec* FindField(std::string_view name);
// The entry a keyword argument or flag stem names ("max_iterations", "max-iterations" and the
// canonical name all work); nullptr when none.
const FieldSpec* FindKeyword(std::string_view keyword);
// The entry of `name`; std::logic_error when the table lacks it (a programming error).
const FieldSpec& Field(std::string_view name);

// Checks `value` against the field; returns it (an integer as an integer, a number as a
// double). `shown` is the value as typed, for messages ("": its JSON text).
nlohmann::json CheckField(const FieldSpec& field, const nlohmann::json& value,
                          const std::string& shown = "");
double ReadNumberField(const FieldSpec& field, const nlohmann::json& value,
                       const std::string& shown = "");
int ReadIntegerField(const FieldSpec& field, const nlohmann::json& value,
                     const std::string& shown = "");
bool ReadBoolField(const FieldSpec& field, const nlohmann::json& value,
                   const std::string& shown = "");
std::string ReadTextField(const FieldSpec& field, const nlohmann::json& value,
                          const std::string& shown = "");

// A flag's text as the field's JSON value: a number for kNumber/kInteger when it reads as one
// (else the text, so that CheckField says what is wrong), true/false for kBool, else the text.
nlohmann::json FieldValueFromText(const FieldSpec& field, const std::string& text);

// Checks `value` and sets the field in *mission (degrees to radians where the mission keeps
// radians). Fields that are not the mission's own (guess, window, ...) raise std::logic_error.
void SetMissionField(Mission* mission, const FieldSpec& field, const nlohmann::json& value,
                     const std::string& shown = "");

// The checks between fields (each alone already checked): slow_step_iterations above
// fast_step_iterations unless 0. FieldError naming the field otherwise.
void CheckMissionFields(const Mission& mission);

// Shortest text that reads back to `v` ("0.1", "1e+06", "100").
std::string ShortestText(double v);

}  // namespace sailtraj

#include "afFiducialFile.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace af
{
namespace
{
using Json = nlohmann::json;

/// A parse failure at a line of the file (0: no line).
struct FileError : std::runtime_error
{
  FileError(int line, const std::string& message)
    : std::runtime_error(message)
    , Line(line)
  {
  }
  int Line;
};

std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string Trim(const std::string& s)
{
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
  {
    return "";
  }
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() &&
    s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The file's lines, without line ends and a leading byte-order mark.
std::vector<std::string> Lines(const std::string& text)
{
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line))
  {
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    lines.push_back(line);
  }
  if (!lines.empty() && lines[0].compare(0, 3, "\xEF\xBB\xBF") == 0)
  {
    lines[0].erase(0, 3);
  }
  return lines;
}

/// Comma-separated fields, trimmed; double-quoted fields may hold commas ("" is a quote).
std::vector<std::string> SplitFields(const std::string& line, int lineNumber)
{
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false, wasQuoted = false;
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (quoted)
    {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
      {
        field += '"';
        ++i;
      }
      else if (c == '"')
      {
        quoted = false;
      }
      else
      {
        field += c;
      }
    }
    else if (c == '"' && Trim(field).empty())
    {
      quoted = wasQuoted = true;
      field.clear();
    }
    else if (c == ',')
    {
      fields.push_back(wasQuoted ? field : Trim(field));
      field.clear();
      wasQuoted = false;
    }
    else if (!(wasQuoted && (c == ' ' || c == '\t')))
    {
      field += c;
    }
  }
  if (quoted)
  {
    throw FileError(lineNumber, "a quoted field is not closed; add the closing '\"'");
  }
  fields.push_back(wasQuoted ? field : Trim(field));
  return fields;
}

bool ParseNumber(const std::string& text, double& value)
{
  if (text.empty())
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(value);
}

double FieldNumber(const std::vector<std::string>& fields, int column,
                   const std::string& columnName, int line)
{
  double value = 0;
  if (!ParseNumber(fields[column], value))
  {
    throw FileError(
      line, "column '" + columnName + "' is '" + fields[column] + "', not a finite number (mm)");
  }
  return value;
}

/// Which column holds what; -1 when absent.
struct Columns
{
  int Label = -1;
  int X = -1, Y = -1, Z = -1;
  std::vector<std::string> Names;
  int Needed() const { return std::max({ X, Y, Z }) + 1; }
};

bool ParseCoordinateSystem(const std::string& value, FiducialCoordinates& out)
{
  const std::string v = Lower(Trim(value));
  if (v == "ras" || v == "0")
  {
    out = FiducialCoordinates::RAS;
    return true;
  }
  if (v == "lps" || v == "1")
  {
    out = FiducialCoordinates::LPS;
    return true;
  }
  return false;
}

/// A "# key = value" comment line: the lower-case key and the value; false for other comments.
bool CommentSetting(const std::string& line, std::string& key, std::string& value)
{
  const std::string body = Trim(line.substr(1));
  const auto eq = body.find('=');
  if (eq == std::string::npos)
  {
    return false;
  }
  key = Lower(Trim(body.substr(0, eq)));
  value = Trim(body.substr(eq + 1));
  return true;
}

/// Labels: generate the missing ones, refuse repeats (naming both lines or points).
void FinishLabels(FiducialSet& set)
{
  std::map<std::string, std::size_t> seen;
  const auto where = [&](std::size_t i)
  {
    return set.Points[i].Line > 0 ? "line " + std::to_string(set.Points[i].Line)
                                  : "point " + std::to_string(i + 1);
  };
  for (std::size_t i = 0; i < set.Points.size(); ++i)
  {
    Fiducial& p = set.Points[i];
    if (p.Label.empty())
    {
      p.Label = "F-" + std::to_string(i + 1);
      p.LabelGenerated = true;
    }
  }
  for (std::size_t i = 0; i < set.Points.size(); ++i)
  {
    const Fiducial& p = set.Points[i];
    const auto [found, inserted] = seen.emplace(p.Label, i);
    if (!inserted)
    {
      throw FileError(
        p.Line,
        "label '" + p.Label + "' " +
          (p.LabelGenerated ? "(given to " + where(i) + ", which has none) " : std::string()) +
          "repeats the label of " + where(found->second) +
          "; labels must be unique (points are paired by label)");
    }
  }
}

FiducialSet Failure(FiducialSet set, const std::string& name, const FileError& e)
{
  set.Ok = false;
  set.Points.clear();
  set.Error =
    "'" + name + "'" + (e.Line > 0 ? ", line " + std::to_string(e.Line) : "") + ": " + e.what();
  return set;
}

/// A parsed set as the readers return it: in its stored coordinates, a warning when it is empty.
FiducialSet Finished(FiducialSet set, const std::string& name)
{
  set.Coordinates = set.Stored;
  if (set.Points.empty())
  {
    set.Warnings.push_back("'" + name + "' holds no points");
  }
  return set;
}

/// The points of data lines laid out as `columns` (shared by CSV and .fcsv).
void ReadRows(FiducialSet& set, const std::vector<std::string>& fields, const Columns& columns,
              int line, bool strictCount)
{
  const bool tooFew = static_cast<int>(fields.size()) < columns.Needed();
  if (tooFew || (strictCount && fields.size() > columns.Names.size()))
  {
    std::ostringstream msg;
    msg << fields.size() << (fields.size() == 1 ? " field" : " fields") << " where the columns are "
        << columns.Names.size() << " (";
    for (std::size_t i = 0; i < columns.Names.size(); ++i)
    {
      msg << (i ? "," : "") << columns.Names[i];
    }
    if (tooFew)
    {
      msg << "); x, y and z are fields " << columns.X + 1 << ", " << columns.Y + 1 << " and "
          << columns.Z + 1;
    }
    else
    {
      msg << "); remove the extra fields or name them in the header";
    }
    throw FileError(line, msg.str());
  }
  Fiducial p;
  p.Line = line;
  p.Position = { FieldNumber(fields, columns.X, columns.Names[columns.X], line),
                 FieldNumber(fields, columns.Y, columns.Names[columns.Y], line),
                 FieldNumber(fields, columns.Z, columns.Names[columns.Z], line) };
  if (columns.Label >= 0 && columns.Label < static_cast<int>(fields.size()))
  {
    p.Label = fields[columns.Label];
  }
  set.Points.push_back(p);
}

/// What a CSV file's comments and its first line have said so far.
struct CsvLayout
{
  Columns Fields;
  bool Known = false;    ///< the first line that is not a comment has been read
  bool Strict = true;    ///< fields beyond the named columns are refused
  bool Declared = false; ///< a CoordinateSystem comment was given
  FiducialCoordinates DeclaredSystem = FiducialCoordinates::LPS;
};

/// A comment line: only "# CoordinateSystem = RAS|LPS" says anything.
void ReadCsvComment(const std::string& line, int lineNumber, CsvLayout& layout)
{
  std::string key, value;
  if (CommentSetting(line, key, value) && key == "coordinatesystem")
  {
    if (!ParseCoordinateSystem(value, layout.DeclaredSystem))
    {
      throw FileError(lineNumber,
                      "CoordinateSystem '" + value + "' is not supported; use RAS or LPS");
    }
    layout.Declared = true;
  }
}

/// A header naming x, y, z (or l, p, s / r, a, s) sets the columns and the coordinates stored;
/// false when the line names no such columns.
bool ReadCsvHeader(const std::vector<std::string>& fields, CsvLayout& layout,
                   FiducialCoordinates& stored)
{
  std::map<std::string, int> index;
  for (std::size_t c = 0; c < fields.size(); ++c)
  {
    index.emplace(Lower(fields[c]), static_cast<int>(c));
  }
  const auto has = [&](const char* a, const char* b, const char* c)
  { return index.count(a) && index.count(b) && index.count(c); };
  const char* axes[3] = { nullptr, nullptr, nullptr };
  if (has("x", "y", "z"))
  {
    axes[0] = "x", axes[1] = "y", axes[2] = "z";
    stored = layout.DeclaredSystem;
  }
  else if (has("l", "p", "s"))
  {
    axes[0] = "l", axes[1] = "p", axes[2] = "s";
    stored = FiducialCoordinates::LPS;
  }
  else if (has("r", "a", "s"))
  {
    axes[0] = "r", axes[1] = "a", axes[2] = "s";
    stored = FiducialCoordinates::RAS;
  }
  if (!axes[0])
  {
    return false;
  }
  Columns& columns = layout.Fields;
  columns.Names = fields;
  columns.X = index[axes[0]];
  columns.Y = index[axes[1]];
  columns.Z = index[axes[2]];
  columns.Label =
    index.count("label") ? index["label"] : (index.count("name") ? index["name"] : -1);
  return true;
}

/// The first line that is not a comment: a header (true), or else the first point, whose fields
/// (x,y,z or label,x,y,z) set the columns (false).
bool ReadCsvLayout(const std::vector<std::string>& fields, int lineNumber, CsvLayout& layout,
                   FiducialSet& set)
{
  layout.Known = true;
  if (ReadCsvHeader(fields, layout, set.Stored))
  {
    return true;
  }
  Columns& columns = layout.Fields;
  if (fields.size() == 3)
  {
    columns.Names = { "x", "y", "z" };
    columns.X = 0, columns.Y = 1, columns.Z = 2;
  }
  else if (fields.size() >= 4)
  {
    columns.Names = { "label", "x", "y", "z" };
    columns.Label = 0, columns.X = 1, columns.Y = 2, columns.Z = 3;
    layout.Strict = false; // further fields (descriptions, flags) are ignored
  }
  double ignored = 0;
  if (fields.size() < 3 || !ParseNumber(fields[columns.X], ignored) ||
      !ParseNumber(fields[columns.Y], ignored) || !ParseNumber(fields[columns.Z], ignored))
  {
    throw FileError(lineNumber,
                    "the first line is neither a header naming columns x, y and z (and "
                    "optionally label) nor a point (x,y,z or label,x,y,z)");
  }
  set.Stored = layout.DeclaredSystem;
  return false;
}

/// A markups file's JSON, or what to report: the line of a syntax error, or a number too large.
std::optional<FileError> ParseMarkupsText(const std::string& text, Json& root)
{
  try
  {
    root = Json::parse(text);
  }
  catch (const Json::parse_error& e)
  {
    int line = 1;
    const std::size_t end = std::min<std::size_t>(e.byte, text.size());
    for (std::size_t i = 0; i + 1 < end; ++i)
    {
      line += text[i] == '\n';
    }
    return FileError(line, "not valid JSON; fix the syntax");
  }
  catch (const Json::out_of_range&)
  {
    // A number beyond a double's range (1e999): the parser refuses it before any key is read.
    return FileError(0,
                     "a number is too large for a double (such as 1e999); write "
                     "finite coordinates");
  }
  return std::nullopt;
}

/// The first of the file's markups, the one read (a warning when there are more).
const Json& FirstMarkup(const Json& root, const std::string& name, FiducialSet& set)
{
  if (!root.is_object() || !root.contains("markups") || !root["markups"].is_array() ||
      root["markups"].empty())
  {
    throw FileError(0, "a markups file is an object with a non-empty \"markups\" array");
  }
  const Json& markups = root["markups"];
  if (markups.size() > 1)
  {
    set.Warnings.push_back("'" + name + "' holds " + std::to_string(markups.size()) +
                           " markups; the first is read");
  }
  const Json& first = markups[0];
  if (!first.is_object())
  {
    throw FileError(0, "markups[0] must be an object");
  }
  return first;
}

/// The markup's coordinate system (into `stored`) and its units: the factor to mm.
double ReadMarkupCoordinates(const Json& markup, FiducialCoordinates& stored)
{
  if (markup.contains("coordinateSystem"))
  {
    const Json& cs = markup["coordinateSystem"];
    if (!cs.is_string() || !ParseCoordinateSystem(cs.get<std::string>(), stored))
    {
      throw FileError(0,
                      "markups[0].coordinateSystem is " + cs.dump() + "; use \"LPS\" or \"RAS\"");
    }
  }
  double scale = 1.0;
  if (markup.contains("coordinateUnits"))
  {
    const Json& units = markup["coordinateUnits"];
    const std::string u = units.is_string() ? Lower(units.get<std::string>()) : "";
    if (u == "um")
    {
      scale = 1e-3;
    }
    else if (u != "mm")
    {
      throw FileError(0,
                      "markups[0].coordinateUnits is " + units.dump() + "; use \"mm\" or \"um\"");
    }
  }
  return scale;
}

/// Control point i, its position scaled to mm; false for one without a position that says so
/// (missing, undefined), which is left out.
bool ReadControlPoint(const Json& point, std::size_t i, double scale, Fiducial& p)
{
  const std::string where = "markups[0].controlPoints[" + std::to_string(i) + "]";
  if (!point.is_object())
  {
    throw FileError(0, where + " must be an object");
  }
  const std::string status = point.contains("positionStatus") && point["positionStatus"].is_string()
    ? point["positionStatus"].get<std::string>()
    : "defined";
  if (!point.contains("position") && (status == "missing" || status == "undefined"))
  {
    return false;
  }
  const Json position = point.contains("position") ? point["position"] : Json();
  if (!position.is_array() || position.size() != 3)
  {
    throw FileError(0, where + ".position must be three numbers (mm)");
  }
  for (int k = 0; k < 3; ++k)
  {
    if (!position[k].is_number() || !std::isfinite(position[k].get<double>()))
    {
      throw FileError(0,
                      where + ".position[" + std::to_string(k) + "] is " + position[k].dump() +
                        ", not a finite number");
    }
    p.Position[k] = position[k].get<double>() * scale;
  }
  if (point.contains("label"))
  {
    if (!point["label"].is_string())
    {
      throw FileError(0, where + ".label must be a string");
    }
    p.Label = Trim(point["label"].get<std::string>());
  }
  return true;
}

/// The markup's control points (a warning naming how many were left out).
void ReadControlPoints(const Json& markup, double scale, const std::string& name, FiducialSet& set)
{
  const Json empty = Json::array();
  const Json& points = markup.contains("controlPoints") ? markup["controlPoints"] : empty;
  if (!points.is_array())
  {
    throw FileError(0, "markups[0].controlPoints must be an array");
  }
  int skipped = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    Fiducial p;
    if (ReadControlPoint(points[i], i, scale, p))
    {
      set.Points.push_back(p);
    }
    else
    {
      ++skipped;
    }
  }
  if (skipped)
  {
    set.Warnings.push_back("'" + name + "': " + std::to_string(skipped) +
                           " control points without a position were left out");
  }
}
} // namespace

const char* FiducialCoordinatesName(FiducialCoordinates c)
{
  return c == FiducialCoordinates::RAS ? "RAS" : "LPS";
}

FiducialFormat FiducialFormatFromName(const std::string& path)
{
  const std::string lower = Lower(path);
  if (EndsWith(lower, ".fcsv"))
  {
    return FiducialFormat::Fcsv;
  }
  if (EndsWith(lower, ".json"))
  {
    return FiducialFormat::MarkupsJson;
  }
  if (EndsWith(lower, ".csv") || EndsWith(lower, ".txt"))
  {
    return FiducialFormat::Csv;
  }
  return FiducialFormat::Unknown;
}

FiducialSet ParseFiducialCsv(const std::string& text, const std::string& name)
{
  FiducialSet set;
  set.Format = "CSV";
  try
  {
    const std::vector<std::string> lines = Lines(text);
    CsvLayout layout;
    for (std::size_t i = 0; i < lines.size(); ++i)
    {
      const int lineNumber = static_cast<int>(i) + 1;
      const std::string line = Trim(lines[i]);
      if (line.empty())
      {
        continue;
      }
      if (line[0] == '#')
      {
        ReadCsvComment(line, lineNumber, layout);
        continue;
      }
      const std::vector<std::string> fields = SplitFields(line, lineNumber);
      if (!layout.Known && ReadCsvLayout(fields, lineNumber, layout, set))
      {
        continue;
      }
      ReadRows(set, fields, layout.Fields, lineNumber, layout.Strict);
    }
    if (layout.Declared && set.Stored != layout.DeclaredSystem)
    {
      set.Warnings.push_back("'" + name + "': the columns' names decide the coordinate system (" +
                             FiducialCoordinatesName(set.Stored) +
                             "), not the CoordinateSystem comment");
    }
    FinishLabels(set);
  }
  catch (const FileError& e)
  {
    return Failure(set, name, e);
  }
  return Finished(set, name);
}

FiducialSet ParseFiducialFcsv(const std::string& text, const std::string& name)
{
  FiducialSet set;
  set.Format = "FCSV";
  set.Stored = FiducialCoordinates::RAS; // 3D Slicer's before it wrote the line
  try
  {
    Columns columns;
    columns.Names = { "id", "x",   "y",   "z",    "ow",    "ox",   "oy",
                      "oz", "vis", "sel", "lock", "label", "desc", "associatedNodeID" };
    columns.X = 1, columns.Y = 2, columns.Z = 3, columns.Label = 11;
    const std::vector<std::string> lines = Lines(text);
    std::string key, value;
    for (std::size_t i = 0; i < lines.size(); ++i)
    {
      const int lineNumber = static_cast<int>(i) + 1;
      const std::string line = Trim(lines[i]);
      if (line.empty())
      {
        continue;
      }
      if (line[0] == '#')
      {
        if (!CommentSetting(line, key, value))
        {
          continue;
        }
        if (key == "coordinatesystem")
        {
          if (!ParseCoordinateSystem(value, set.Stored))
          {
            throw FileError(lineNumber,
                            "CoordinateSystem '" + value +
                              "' is not supported; use RAS (0) or LPS (1)");
          }
        }
        else if (key == "columns")
        {
          Columns declared;
          declared.Names = SplitFields(value, lineNumber);
          for (std::size_t c = 0; c < declared.Names.size(); ++c)
          {
            const std::string n = Lower(declared.Names[c]);
            int* slot = n == "x" ? &declared.X
              : n == "y"         ? &declared.Y
              : n == "z"         ? &declared.Z
              : n == "label"     ? &declared.Label
                                 : nullptr;
            if (slot)
            {
              *slot = static_cast<int>(c);
            }
          }
          if (declared.X < 0 || declared.Y < 0 || declared.Z < 0)
          {
            throw FileError(lineNumber, "the columns line must name x, y and z");
          }
          columns = declared;
        }
        continue;
      }
      ReadRows(set, SplitFields(line, lineNumber), columns, lineNumber, false);
    }
    FinishLabels(set);
  }
  catch (const FileError& e)
  {
    return Failure(set, name, e);
  }
  return Finished(set, name);
}

FiducialSet ParseFiducialMarkupsJson(const std::string& text, const std::string& name)
{
  FiducialSet set;
  set.Format = "MarkupsJSON";
  Json root;
  if (const std::optional<FileError> error = ParseMarkupsText(text, root))
  {
    return Failure(set, name, *error);
  }
  try
  {
    const Json& first = FirstMarkup(root, name, set);
    const double scale = ReadMarkupCoordinates(first, set.Stored);
    ReadControlPoints(first, scale, name, set);
    FinishLabels(set);
  }
  catch (const FileError& e)
  {
    return Failure(set, name, e);
  }
  catch (const Json::exception& e)
  {
    return Failure(set, name, FileError(0, e.what()));
  }
  return Finished(set, name);
}

FiducialSet ReadFiducialFile(const std::string& path)
{
  FiducialSet set;
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    set.Ok = false;
    set.Error = "cannot open '" + path + "'";
    return set;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  switch (FiducialFormatFromName(path))
  {
    case FiducialFormat::Fcsv:
      return ParseFiducialFcsv(text, path);
    case FiducialFormat::MarkupsJson:
      return ParseFiducialMarkupsJson(text, path);
    case FiducialFormat::Csv:
      return Lower(text.substr(0, 40)).find("# markups fiducial file") != std::string::npos
        ? ParseFiducialFcsv(text, path)
        : ParseFiducialCsv(text, path);
    case FiducialFormat::Unknown:
      break;
  }
  set.Ok = false;
  set.Error = "'" + path +
    "' is not a fiducial file this reader knows; name it .csv, .fcsv or "
    ".mrk.json";
  return set;
}

void ConvertFiducialsToLps(FiducialSet& set)
{
  if (set.Coordinates == FiducialCoordinates::RAS)
  {
    for (Fiducial& p : set.Points)
    {
      p.Position[0] = -p.Position[0];
      p.Position[1] = -p.Position[1];
    }
    set.Coordinates = FiducialCoordinates::LPS;
  }
}
} // namespace af

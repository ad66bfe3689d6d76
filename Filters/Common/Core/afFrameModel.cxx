#include "afFrameModel.h"

#include "afEmbeddedFrameModels.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace af
{
namespace
{
using Json = nlohmann::json;

// Geometric tolerance of a model's construction (mm): the diagonal must meet the parallel rods to
// this.
constexpr double ModelToleranceMm = 1e-3;

Vec3 ReadPoint(const Json& value, const std::string& what)
{
  if (!value.is_array() || value.size() != 3)
  {
    throw std::runtime_error(what + " must be an array of three numbers (mm)");
  }
  Vec3 p;
  for (int i = 0; i < 3; ++i)
  {
    if (!value[i].is_number())
    {
      throw std::runtime_error(what + " must be an array of three numbers (mm)");
    }
    p[i] = value[i].get<double>();
    if (!std::isfinite(p[i]))
    {
      throw std::runtime_error(what + " is not finite");
    }
  }
  return p;
}

FrameRod ReadRod(const Json& rods, const char* key, const std::string& localizer)
{
  const std::string what = "localizer '" + localizer + "' rod '" + key + "'";
  if (!rods.contains(key) || !rods[key].is_array() || rods[key].size() != 2)
  {
    throw std::runtime_error(what + " must be [[x, y, z], [x, y, z]] (start and end, mm)");
  }
  FrameRod rod;
  rod.Name = localizer + "-" + key;
  rod.Start = ReadPoint(rods[key][0], what + " start");
  rod.End = ReadPoint(rods[key][1], what + " end");
  if ((rod.End - rod.Start).norm() < 1.0)
  {
    throw std::runtime_error(what + " is shorter than 1 mm");
  }
  return rod;
}

void CheckLocalizerShape(const FrameLocalizer& loc)
{
  const FrameRod& first = loc.Rods[0];
  const FrameRod& diagonal = loc.Rods[1];
  const FrameRod& second = loc.Rods[2];
  const std::string what = "localizer '" + loc.Name + "'";
  const Vec3 d1 = (first.End - first.Start).normalized();
  const Vec3 d2 = (second.End - second.Start).normalized();
  if (d1.cross(d2).norm() > 1e-6 || d1.dot(d2) < 0)
  {
    throw std::runtime_error(what +
                             ": the first and second rods must be parallel and point the same way");
  }
  if ((diagonal.Start - first.Start).norm() > ModelToleranceMm ||
      (diagonal.End - second.End).norm() > ModelToleranceMm)
  {
    throw std::runtime_error(
      what + ": the diagonal must run from the first rod's start to the second rod's end");
  }
  // Two parallel rods and a diagonal joining them always lie in one plane; the rods must not
  // coincide.
  if (d1.cross(second.Start - first.Start).norm() < 1.0)
  {
    throw std::runtime_error(what + ": the parallel rods coincide");
  }
}

std::string ReadString(const Json& object, const char* key, const std::string& what)
{
  if (!object.contains(key) || !object[key].is_string() || object[key].get<std::string>().empty())
  {
    throw std::runtime_error(what + " needs a non-empty string '" + key + "'");
  }
  return object[key].get<std::string>();
}

double ReadPositive(const Json& object, const char* key, const std::string& what)
{
  if (!object.contains(key) || !object[key].is_number() || !(object[key].get<double>() > 0))
  {
    throw std::runtime_error(what + " needs a positive number '" + key + "'");
  }
  return object[key].get<double>();
}

/// The document's array `key` (it may be empty); throws when it is missing or not an array.
const Json& RequiredArray(const Json& doc, const char* key)
{
  if (!doc.contains(key) || !doc[key].is_array())
  {
    throw std::runtime_error(std::string("'") + key + "' must be an array (it may be empty)");
  }
  return doc[key];
}

/// `name` (of a `kind`: "localizer name", "pellet label") added to those seen; throws when it was
/// seen before.
void AddUnique(std::set<std::string>& seen, const std::string& name, const char* kind)
{
  if (!seen.insert(name).second)
  {
    throw std::runtime_error(std::string(kind) + " '" + name + "' is used twice");
  }
}

/// The document's header: its format, version and units must be AngioFusion's frame model's.
void CheckHeader(const Json& doc)
{
  if (!doc.is_object())
  {
    throw std::runtime_error("the document must be a JSON object");
  }
  if (doc.value("format", "") != "angiofusion-frame-model")
  {
    throw std::runtime_error("'format' must be \"angiofusion-frame-model\"");
  }
  if (doc.value("version", 0) != 1)
  {
    throw std::runtime_error("'version' must be 1");
  }
  if (doc.value("units", "") != "mm")
  {
    throw std::runtime_error("'units' must be \"mm\"");
  }
}

/// One localizer of the "localizers" array, its name not among `names` (which it joins).
FrameLocalizer ReadLocalizer(const Json& item, std::set<std::string>& names)
{
  FrameLocalizer loc;
  loc.Name = ReadString(item, "name", "a localizer");
  AddUnique(names, loc.Name, "localizer name");
  const std::string what = "localizer '" + loc.Name + "'";
  loc.Plate = ReadString(item, "plate", what);
  loc.RodDiameter = ReadPositive(item, "rod_diameter_mm", what);
  if (!item.contains("modalities") || !item["modalities"].is_array() || item["modalities"].empty())
  {
    throw std::runtime_error(what + " needs 'modalities', a list of \"CT\" and/or \"MR\"");
  }
  for (const Json& mod : item["modalities"])
  {
    const std::string s = mod.is_string() ? mod.get<std::string>() : "";
    if (s != "CT" && s != "MR")
    {
      throw std::runtime_error(what + ": modality must be \"CT\" or \"MR\"");
    }
    loc.Modalities.push_back(s);
  }
  if (!item.contains("rods") || !item["rods"].is_object())
  {
    throw std::runtime_error(what + " needs 'rods' with 'first', 'diagonal' and 'second'");
  }
  loc.Rods[0] = ReadRod(item["rods"], "first", loc.Name);
  loc.Rods[1] = ReadRod(item["rods"], "diagonal", loc.Name);
  loc.Rods[2] = ReadRod(item["rods"], "second", loc.Name);
  CheckLocalizerShape(loc);
  return loc;
}

/// One pellet of the "pellets" array, its label not among `labels` (which it joins).
FramePellet ReadPellet(const Json& item, std::set<std::string>& labels)
{
  FramePellet pellet;
  pellet.Label = ReadString(item, "label", "a pellet");
  AddUnique(labels, pellet.Label, "pellet label");
  const std::string what = "pellet '" + pellet.Label + "'";
  pellet.Plate = ReadString(item, "plate", what);
  pellet.View = ReadString(item, "view", what);
  if (pellet.View != "PA" && pellet.View != "LAT")
  {
    throw std::runtime_error(what + ": 'view' must be \"PA\" or \"LAT\"");
  }
  if (!item.contains("position"))
  {
    throw std::runtime_error(what + " needs 'position' [x, y, z] (mm)");
  }
  pellet.Position = ReadPoint(item["position"], what + " position");
  pellet.Diameter = ReadPositive(item, "diameter_mm", what);
  return pellet;
}

void ParseOrThrow(const std::string& text, FrameModel& model)
{
  const Json doc = Json::parse(text);
  CheckHeader(doc);
  FrameModel m;
  m.Name = ReadString(doc, "name", "the model");
  m.Description = doc.value("description", "");
  if (doc.contains("axes") && doc["axes"].is_object())
  {
    const Json& axes = doc["axes"];
    m.Origin = axes.value("origin", "");
    m.AxisX = axes.value("x", "");
    m.AxisY = axes.value("y", "");
    m.AxisZ = axes.value("z", "");
  }
  std::set<std::string> names, labels;
  for (const Json& item : RequiredArray(doc, "localizers"))
  {
    m.Localizers.push_back(ReadLocalizer(item, names));
  }
  for (const Json& item : RequiredArray(doc, "pellets"))
  {
    m.Pellets.push_back(ReadPellet(item, labels));
  }
  if (m.Localizers.empty() && m.Pellets.empty())
  {
    throw std::runtime_error("the model has neither localizers nor pellets");
  }
  m.Json = text;
  model = std::move(m);
}
} // namespace

bool FrameLocalizer::UsedBy(const std::string& modality) const
{
  for (const std::string& m : this->Modalities)
  {
    if (m == modality)
    {
      return true;
    }
  }
  return false;
}

bool ParseFrameModel(const std::string& json, FrameModel& model, std::string& error)
{
  try
  {
    ParseOrThrow(json, model);
    return true;
  }
  catch (const std::exception& e)
  {
    error = std::string("invalid frame model: ") + e.what();
    return false;
  }
}

bool ReadFrameModelFile(const std::string& path, FrameModel& model, std::string& error)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    error = "cannot open frame model file '" + path + "'";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (!ParseFrameModel(text.str(), model, error))
  {
    error = path + ": " + error;
    return false;
  }
  return true;
}

bool GetEmbeddedFrameModel(const std::string& name, FrameModel& model, std::string& error)
{
  for (const auto& entry : detail::EmbeddedFrameModels)
  {
    if (name == entry.Name)
    {
      return ParseFrameModel(entry.Json, model, error);
    }
  }
  error = "no frame model named '" + name + "' is built in";
  return false;
}

std::vector<std::string> EmbeddedFrameModelNames()
{
  std::vector<std::string> names;
  for (const auto& entry : detail::EmbeddedFrameModels)
  {
    names.emplace_back(entry.Name);
  }
  return names;
}

bool NominalFrameFromPatient(const FrameModel& model, Mat3& frameFromPatient)
{
  const auto direction = [](std::string word, Vec3& d)
  {
    std::transform(word.begin(), word.end(), word.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const std::size_t to = word.rfind("to ");
    if (to != std::string::npos)
    {
      word = word.substr(to + 3);
    }
    const std::pair<const char*, Vec3> names[] = { { "left", Vec3(1, 0, 0) },
                                                   { "right", Vec3(-1, 0, 0) },
                                                   { "posterior", Vec3(0, 1, 0) },
                                                   { "anterior", Vec3(0, -1, 0) },
                                                   { "superior", Vec3(0, 0, 1) },
                                                   { "inferior", Vec3(0, 0, -1) } };
    int found = 0;
    for (const auto& n : names)
    {
      if (word.find(n.first) != std::string::npos)
      {
        d = n.second;
        ++found;
      }
    }
    return found == 1;
  };
  Vec3 x = Vec3::Zero(), y = Vec3::Zero(), z = Vec3::Zero();
  if (!direction(model.AxisX, x) || !direction(model.AxisY, y) || !direction(model.AxisZ, z))
  {
    return false;
  }
  frameFromPatient.row(0) = x.transpose();
  frameFromPatient.row(1) = y.transpose();
  frameFromPatient.row(2) = z.transpose();
  return std::abs(frameFromPatient.determinant() - 1.0) < 1e-9;
}
} // namespace af

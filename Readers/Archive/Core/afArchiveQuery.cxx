#include "afArchiveQuery.h"

#include <cctype>
#include <cstdio>

namespace af
{
namespace
{
std::string Trim(const std::string& s)
{
  const std::size_t b = s.find_first_not_of(' ');
  if (b == std::string::npos)
  {
    return std::string();
  }
  const std::size_t e = s.find_last_not_of(' ');
  return s.substr(b, e - b + 1);
}

bool IsLeapYear(int y)
{
  return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

// Remove a trailing "/" so that paths join with exactly one.
std::string StripSlash(std::string base)
{
  while (!base.empty() && base.back() == '/')
  {
    base.pop_back();
  }
  return base;
}

void AddParameter(std::string& url, bool& first, const char* key, const std::string& value)
{
  if (value.empty())
  {
    return;
  }
  url += first ? "?" : "&";
  first = false;
  url += key;
  url += "=";
  url += QidoValueEncode(value);
}
} // namespace

bool CheckAETitle(const std::string& title, const char* what, std::string& error)
{
  const std::string t = Trim(title);
  if (t.empty())
  {
    error = std::string(what) + " is empty; set the AE title (1 to 16 characters)";
    return false;
  }
  if (t.size() > 16)
  {
    error = std::string(what) + " '" + t + "' is longer than 16 characters";
    return false;
  }
  for (char c : t)
  {
    if (c < 0x20 || c > 0x7e || c == '\\')
    {
      error = std::string(what) + " '" + t +
        "' holds a character an AE title may not (use letters, digits, '_' or '-')";
      return false;
    }
  }
  return true;
}

bool IsValidUid(const std::string& uid)
{
  if (uid.empty() || uid.size() > 64 || uid.front() == '.' || uid.back() == '.')
  {
    return false;
  }
  std::size_t componentStart = 0;
  for (std::size_t i = 0; i < uid.size(); ++i)
  {
    const char c = uid[i];
    if (c == '.')
    {
      if (i == componentStart)
      {
        return false; // an empty component
      }
      componentStart = i + 1;
    }
    else if (c < '0' || c > '9')
    {
      return false;
    }
    else if (c == '0' && i == componentStart && i + 1 < uid.size() && uid[i + 1] != '.')
    {
      return false; // a component with a leading zero
    }
  }
  return true;
}

bool NormalizeDicomDate(const std::string& text, std::string& date, std::string& error)
{
  std::string digits;
  const std::string t = Trim(text);
  if (t.empty())
  {
    date.clear();
    return true;
  }
  if (t.size() == 10 && t[4] == '-' && t[7] == '-')
  {
    digits = t.substr(0, 4) + t.substr(5, 2) + t.substr(8, 2);
  }
  else
  {
    digits = t;
  }
  bool ok = digits.size() == 8;
  for (char c : digits)
  {
    ok = ok && std::isdigit(static_cast<unsigned char>(c));
  }
  if (ok)
  {
    const int y = std::stoi(digits.substr(0, 4)), m = std::stoi(digits.substr(4, 2)),
              d = std::stoi(digits.substr(6, 2));
    static const int days[12] = { 31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31 };
    ok = y >= 1800 && m >= 1 && m <= 12 && d >= 1 &&
      d <= days[m - 1] + (m == 2 && IsLeapYear(y) ? 1 : 0);
  }
  if (!ok)
  {
    error = "'" + text + "' is not a date; write YYYYMMDD or YYYY-MM-DD (for example 20240131)";
    return false;
  }
  date = digits;
  return true;
}

bool BuildDateRange(const std::string& from, const std::string& to, std::string& range,
                    std::string& error)
{
  std::string a, b;
  if (!NormalizeDicomDate(from, a, error) || !NormalizeDicomDate(to, b, error))
  {
    error = "study date: " + error;
    return false;
  }
  if (!a.empty() && !b.empty() && b < a)
  {
    error = "study date range ends (" + b + ") before it starts (" + a + "); swap the dates";
    return false;
  }
  if (a.empty() && b.empty())
  {
    range.clear();
  }
  else if (a == b)
  {
    range = a;
  }
  else
  {
    range = a + "-" + b;
  }
  return true;
}

bool CheckMatchingKey(const std::string& value, const char* what, bool allowWildcards,
                      std::string& error)
{
  if (value.size() > 64)
  {
    error = std::string(what) + " is longer than 64 characters";
    return false;
  }
  for (char c : value)
  {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\\')
    {
      error = std::string(what) + " '" + value +
        "' holds a backslash; query one value at a time (use * or ? as wildcards)";
      return false;
    }
    if (u < 0x20 || u == 0x7f)
    {
      error = std::string(what) + " holds a control character";
      return false;
    }
    if (!allowWildcards && (c == '*' || c == '?'))
    {
      error = std::string(what) + " '" + value + "' may not hold wildcards; name one value";
      return false;
    }
  }
  return true;
}

bool CheckArchiveQuery(const ArchiveQuery& q, std::string& error)
{
  std::string range;
  if (!CheckMatchingKey(q.PatientID, "PatientID", true, error) ||
      !CheckMatchingKey(q.PatientName, "PatientName", true, error) ||
      !CheckMatchingKey(q.AccessionNumber, "AccessionNumber", true, error) ||
      !CheckMatchingKey(q.Modality, "Modality", false, error) ||
      !BuildDateRange(q.StudyDateFrom, q.StudyDateTo, range, error))
  {
    return false;
  }
  if (q.Modality.size() > 16)
  {
    error = "Modality '" + q.Modality + "' is longer than 16 characters (CT, MR, XA...)";
    return false;
  }
  if (!q.StudyInstanceUID.empty() && !IsValidUid(q.StudyInstanceUID))
  {
    error = "StudyInstanceUID '" + q.StudyInstanceUID + "' is not a UID (digits and dots)";
    return false;
  }
  return true;
}

bool MatchesWildcard(const std::string& pattern, const std::string& value)
{
  if (pattern.empty())
  {
    return true; // universal matching
  }
  // Iterative glob matching with one backtrack point (linear in practice, no recursion).
  std::size_t p = 0, v = 0, star = std::string::npos, mark = 0;
  while (v < value.size())
  {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == value[v]))
    {
      ++p;
      ++v;
    }
    else if (p < pattern.size() && pattern[p] == '*')
    {
      star = p++;
      mark = v;
    }
    else if (star != std::string::npos)
    {
      p = star + 1;
      v = ++mark;
    }
    else
    {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*')
  {
    ++p;
  }
  return p == pattern.size();
}

std::string UrlEncode(const std::string& text)
{
  std::string out;
  for (char c : text)
  {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_' || c == '.' || c == '~')
    {
      out += c;
    }
    else
    {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", u);
      out += hex;
    }
  }
  return out;
}

std::string QidoValueEncode(const std::string& text)
{
  std::string out;
  for (char c : text)
  {
    out += c == '*' || c == '?' || c == '^' ? std::string(1, c) : UrlEncode(std::string(1, c));
  }
  return out;
}

std::string QidoStudiesUrl(const std::string& base, const ArchiveQuery& q)
{
  std::string url = StripSlash(base) + "/studies", range, error;
  bool first = true;
  BuildDateRange(q.StudyDateFrom, q.StudyDateTo, range, error);
  AddParameter(url, first, "PatientID", q.PatientID);
  AddParameter(url, first, "PatientName", q.PatientName);
  AddParameter(url, first, "StudyDate", range);
  AddParameter(url, first, "AccessionNumber", q.AccessionNumber);
  AddParameter(url, first, "StudyInstanceUID", q.StudyInstanceUID);
  AddParameter(url, first, "ModalitiesInStudy", q.Modality);
  // Ask for what the series list shows, beyond the study level's required keys.
  for (const char* field : { "PatientBirthDate", "StudyDescription" })
  {
    AddParameter(url, first, "includefield", field);
  }
  return url;
}

std::string QidoSeriesUrl(const std::string& base, const std::string& studyUid,
                          const ArchiveQuery& q)
{
  std::string url = StripSlash(base) + "/studies/" + UrlEncode(studyUid) + "/series";
  bool first = true;
  AddParameter(url, first, "Modality", q.Modality);
  for (const char* field : { "SeriesDescription", "NumberOfSeriesRelatedInstances" })
  {
    AddParameter(url, first, "includefield", field);
  }
  return url;
}

std::string WadoSeriesUrl(const std::string& base, const std::string& studyUid,
                          const std::string& seriesUid)
{
  return StripSlash(base) + "/studies/" + UrlEncode(studyUid) + "/series/" + UrlEncode(seriesUid);
}

std::string DescribeSeries(const ArchiveSeries& s)
{
  std::string text = s.Modality.empty() ? std::string("?") : s.Modality;
  if (!s.SeriesNumber.empty())
  {
    text += "  #" + s.SeriesNumber;
  }
  if (!s.SeriesDescription.empty())
  {
    text += "  " + s.SeriesDescription;
  }
  if (s.NumberOfInstances >= 0)
  {
    text += "  (" + std::to_string(s.NumberOfInstances) +
      (s.NumberOfInstances == 1 ? " image)" : " images)");
  }
  text += "  " + s.PatientName + " [" + s.PatientID + "]";
  if (!s.StudyDate.empty())
  {
    text += "  " + s.StudyDate;
  }
  return text;
}
} // namespace af

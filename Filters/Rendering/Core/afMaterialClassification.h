/**
 * @file afMaterialClassification.h
 * @brief Classification tables for the over compositing: colour and opacity over one scalar or
 * over a pair, and the material-fraction classifications of the thesis (4.1.5) that fill them.
 */
#pragma once

#include <string>
#include <vector>

namespace af
{
/// Colour and opacity over a scalar range, sampled at evenly spaced scalars (linear between).
struct TransferTable
{
  double Minimum = 0.0, Maximum = 1.0;
  std::vector<float> Colour;  ///< r, g, b per entry, 0..1
  std::vector<float> Opacity; ///< per entry, 0..1, for a segment of UnitDistance mm
  double UnitDistance = 1.0;  ///< mm
  int Entries() const { return static_cast<int>(this->Opacity.size()); }
};

/// A material of a material-fraction classification (thesis 4.1.5): its characteristic value
/// (e.g. HU), colour and opacity (per unit distance).
struct Material
{
  double Value = 0.0;
  float Colour[3] = { 1.0f, 1.0f, 1.0f };
  float Opacity = 0.0f;
};

/// The table of a material-fraction classification over [minimum, maximum]: between two
/// materials of neighbouring values a sample is their mixture, the fractions linear in the value
/// (partial volume), beyond the first and last it is all of that material. An entry's colour is
/// the opacity-weighted mixture of the materials' colours, its opacity the mixture of theirs.
/// Materials are sorted by value; fewer than two, or two of one value, is an error.
bool MaterialTable(std::vector<Material> materials, double minimum, double maximum, int entries,
                   TransferTable& table, std::string& error);

/// Materials from a flat list of five numbers each, value, red, green, blue, opacity (as a
/// filter's Materials property holds them): colours clamped to 0..1, a trailing incomplete
/// material left out.
std::vector<Material> MaterialsFromList(const std::vector<double>& list);

/// MaterialTable over the materials' own range, from the lowest value to the highest.
bool MaterialTableOverMaterials(const std::vector<Material>& materials, int entries,
                                TransferTable& table, std::string& error);

/// A material of a two-variable classification (thesis 4.1.5, "use of several variables": T1- and
/// T2-weighted MR): its centre in the plane of the two values, colour and opacity.
struct Material2
{
  double Value[2] = { 0.0, 0.0 };
  float Colour[3] = { 1.0f, 1.0f, 1.0f };
  float Opacity = 0.0f;
};

/// Colour and opacity over a rectangle of two scalars, sampled on Entries x Entries points
/// (bilinear between), the first scalar fastest.
struct TransferTable2
{
  double Minimum[2] = { 0.0, 0.0 }, Maximum[2] = { 1.0, 1.0 };
  int Entries = 0;
  std::vector<float> Colour;  ///< r, g, b per entry
  std::vector<float> Opacity; ///< per entry, for a segment of the table's UnitDistance
};

/// The table of a two-variable material classification, continuous like the one-variable one: the
/// centres, in the table's rectangle scaled to a unit square (so that the units of the two
/// variables do not matter), are joined by their Delaunay triangulation; a point inside a triangle
/// is the mixture of its three materials with the point's barycentric coordinates as fractions,
/// a point outside the triangulation that of the nearest point on its border (two materials,
/// linear along the chord between their centres, as the thesis's nearest-neighbour rule measures
/// distance by that chord). Centres on one line are joined in order along it. Along any chord this
/// is the one-variable partial-volume mixture. Colour and opacity mix as in MaterialTable. Fewer
/// than two materials, two of one centre, or an empty rectangle is an error.
bool MaterialTable2(const std::vector<Material2>& materials, const double minimum[2],
                    const double maximum[2], int entries, TransferTable2& table, std::string& error);

/// The most entries a side a two-variable table is given by the filters: 512^2 entries hold 6 MB
/// (colour, opacity and the compositing's extinction, 24 bytes an entry); a side of the
/// one-variable table's limit, 65536, would be 4.3e9 entries, 103 GB.
constexpr int MaximumTable2Entries = 512;

/// Two-variable materials from a flat list of six numbers each, first value, second value, red,
/// green, blue, opacity: colours clamped to 0..1, a trailing incomplete material left out.
std::vector<Material2> Materials2FromList(const std::vector<double>& list);

/// MaterialTable2 over the rectangle that spans the centres and the data of both variables
/// (dataRange[a] the lowest and highest value of variable a), so that centres sharing one value of
/// a variable leave the data's range to span.
bool MaterialTable2OverData(const std::vector<Material2>& materials, const double dataRange[2][2],
                            int entries, TransferTable2& table, std::string& error);
} // namespace af

// Bad input: every entry of a scene file, given a value outside its allowed
// range or of the wrong kind, is refused with a message that names the entry,
// the value and what is allowed; relations between entries are checked when
// the file is parsed.
#include <apps/scenes/brazilian_scene.h>

#include <deal.II/base/parameter_handler.h>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <gtest/gtest.h>

#include <limits>
#include <sstream>

using namespace Scenes;

namespace
{
  /** deal.II writes entry names in XML with every non-alphanumeric character
   *  as _XX (hex). */
  std::string
  demangle(const std::string &s)
  {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s[i] == '_' && i + 2 < s.size() + 0 && std::isxdigit(s[i + 1]) && std::isxdigit(s[i + 2]))
        {
          out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
          i += 2;
        }
      else
        out += s[i];
    return out;
  }

  struct Entry
  {
    std::string path, name, pattern;
  };

  void
  collect(const boost::property_tree::ptree &node, const std::string &prefix, std::vector<Entry> &out)
  {
    for (const auto &child : node)
      {
        const std::string name = demangle(child.first);
        if (auto p = child.second.get_optional<std::string>("pattern_description"))
          out.push_back({prefix + name, name, *p});
        else
          collect(child.second, prefix + name + "/", out);
      }
  }

  std::string
  number(const double v)
  {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  /** A value that violates the pattern, or "" if every value is allowed. */
  std::string
  bad_value(const std::string &pattern)
  {
    double lo, hi;
    if (std::sscanf(pattern.c_str(), "[Double %lf...%lf", &lo, &hi) == 2 ||
        std::sscanf(pattern.c_str(), "[Double -MAX_DOUBLE...%lf", &hi) == 1)
      return number(lo - std::max(1., std::abs(lo)));
    if (pattern.rfind("[Double -MAX_DOUBLE", 0) == 0 || pattern.rfind("[Double", 0) == 0)
      {
        // lower bound without a number after it: "[Double 0...MAX_DOUBLE"
        if (std::sscanf(pattern.c_str(), "[Double %lf", &lo) == 1)
          return number(lo - std::max(1., std::abs(lo)));
        return "not-a-number";
      }
    long ilo, ihi;
    if (std::sscanf(pattern.c_str(), "[Integer range %ld...%ld", &ilo, &ihi) == 2)
      return std::to_string(ilo - 1);
    if (pattern.rfind("[Integer", 0) == 0)
      return "1.5";
    if (pattern.rfind("[Selection", 0) == 0)
      return "no-such-choice";
    if (pattern.rfind("[Bool", 0) == 0)
      return "maybe";
    return "";
  }
} // namespace

TEST(SceneParameters, EveryEntryRejectsOutOfRangeValuesNamingIt)
{
  dealii::ParameterHandler prm;
  declare_scene_parameters(prm);
  std::stringstream xml;
  prm.print_parameters(xml, dealii::ParameterHandler::XML);
  boost::property_tree::ptree tree;
  boost::property_tree::read_xml(xml, tree);
  std::vector<Entry> entries;
  collect(tree.get_child("ParameterHandler"), "", entries);
  ASSERT_GT(entries.size(), 40u);

  unsigned int tested = 0;
  for (const auto &e : entries)
    {
      const std::string bad = bad_value(e.pattern);
      if (bad.empty())
        continue; // file names: checked when the file is opened
      ++tested;
      dealii::ParameterHandler p;
      declare_scene_parameters(p);
      try
        {
          set_parameter(p, e.path + "=" + bad);
          ADD_FAILURE() << e.path << " = " << bad << " was accepted (pattern " << e.pattern << ")";
        }
      catch (const std::exception &ex)
        {
          const std::string what = ex.what();
          EXPECT_NE(what.find(e.name), std::string::npos) << what;
          EXPECT_NE(what.find(bad), std::string::npos) << what;
          EXPECT_NE(what.find("pattern"), std::string::npos) << what; // the allowed range
        }
      // a word where a number is expected is refused too
      if (e.pattern.rfind("[Double", 0) == 0 || e.pattern.rfind("[Integer", 0) == 0)
        {
          dealii::ParameterHandler q;
          declare_scene_parameters(q);
          EXPECT_THROW(set_parameter(q, e.path + "=abc"), std::exception) << e.path;
        }
    }
  EXPECT_GT(tested, 40u) << "of " << entries.size();
}

TEST(SceneParameters, RelationsAreCheckedAtParse)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
    {"Material/Bond/Tensile strength=0", "Tensile strength"},
    {"Material/Bond/Shear strength=0", "Shear strength"},
    {"Material/Bond/Softening coefficient=1e-4", "Softening coefficient"},
    {"Disk/Diameter=0", "Diameter"},
    {"Disk/Thickness=0", "Thickness"},
    {"Platens/Speed=0", "Speed"},
    {"Platens/Speed=1000", "Speed"},
    {"Packing/Source=hdf5", "Packing/File"},
    {"Output/Directory=", "Output/Directory"},
    // a run that stops at step 1; platens closing at 2v = 45 % of the wave
    // speed sqrt(E/rho) = 0.22 m/s (the old D-based limit let both through)
    {"Loading/Maximum platen strain=0", "Maximum platen strain"},
    {"Material/Density=1e12", "Material/Density = 1e+12"},
  };
  for (const auto &c : cases)
    {
      dealii::ParameterHandler prm;
      declare_scene_parameters(prm);
      set_parameter(prm, c.first);
      BrazilianParameters p;
      try
        {
          p.parse(prm);
          ADD_FAILURE() << c.first << " was accepted";
        }
      catch (const std::exception &e)
        {
          EXPECT_NE(std::string(e.what()).find(c.second), std::string::npos) << e.what();
        }
    }
  // the defaults are a valid scene
  dealii::ParameterHandler prm;
  declare_scene_parameters(prm);
  BrazilianParameters p;
  EXPECT_NO_THROW(p.parse(prm));
}

TEST(SceneParameters, UnknownEntryIsRefused)
{
  dealii::ParameterHandler prm;
  declare_scene_parameters(prm);
  try
    {
      set_parameter(prm, "Material/Bond/Tensile strenght=1e6");
      ADD_FAILURE() << "a misspelt entry was accepted";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("Tensile strenght"), std::string::npos) << e.what();
    }
}

#include <dem/parameters.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <limits>
#include <sstream>

namespace DEM
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  void
  declare_material_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Material");
    prm.declare_entry("Density", "2650", Double(1.), "Particle density rho, kg/m^3.");
    prm.enter_subsection("Contact");
    prm.declare_entry("Contact modulus", "50e9", Double(1e3),
                      "Apparent modulus E_c of the linear point contact, Pa. 3D: K_n = 4 R_a R_b/(R_a+R_b) E_c; "
                      "2D: K_n = 2 min(R_a,R_b) t E_c/(R_a+R_b).");
    prm.declare_entry("Stiffness ratio", "2.5", Double(0.1, 100.), "kappa = K_n/K_s of the point contact.");
    prm.declare_entry("Friction coefficient", "0.5", Double(0., 10.), "Coulomb friction mu between particles.");
    prm.declare_entry("Normal viscous damping", "0", Double(0., 1.),
                      "Critical-damping fraction beta_n of a normal dashpot (0 = none, usual with local damping).");
    prm.declare_entry("Shear viscous damping", "0", Double(0., 1.), "Critical-damping fraction beta_s of a shear dashpot.");
    prm.leave_subsection();
    prm.enter_subsection("Bond");
    prm.declare_entry("Modulus", "50e9", Double(1e3), "Apparent bond modulus E_bar_c, Pa: k_bar_n = E_bar_c/(R_a+R_b).");
    prm.declare_entry("Stiffness ratio", "2.5", Double(0.1, 100.), "kappa_bar = k_bar_n/k_bar_s of the bond.");
    prm.declare_entry("Radius multiplier", "1", Double(0.01, 2.), "lambda_bar: bond radius = lambda_bar min(R_a, R_b).");
    prm.declare_entry("Tensile strength", "20e6", Double(0.), "Bond tensile strength sigma_bar_c, Pa (> 0).");
    prm.declare_entry("Shear strength", "100e6", Double(0.), "Bond shear strength tau_bar_c, Pa (> 0).");
    prm.declare_entry("Brittle", "false", Bool(),
                      "true: classic brittle parallel bond (beta -> infinity, break at the peak); "
                      "false: softening with the coefficient below.");
    prm.declare_entry("Softening coefficient", "0.1", Double(0.),
                      "beta = softening stiffness / loading stiffness (Ma & Huang 2018); the bond is removed "
                      "at the opening u_c (1 + 1/beta). Must be >= 1e-3 (below that the bond is practically "
                      "perfectly plastic and never breaks in tension).");
    prm.declare_entry("Unloading", "secant", Selection("secant|elastic"),
                      "Unloading of a softened bond: secant (toward the origin, damage) or elastic "
                      "(with the loading stiffness, leaving a permanent opening).");
    prm.declare_entry("Bending softening", "elastic", Selection("elastic|scaled"),
                      "Bending moment of a softening bond: elastic (paper-literal, unchanged until the bond "
                      "breaks) or scaled (the bending moment is scaled by the same secant ratio 1 - D as the "
                      "normal force, so a softened bond loses its bending capacity with its tensile one).");
    prm.declare_entry("Softening onset", "normal", Selection("normal|peripheral"),
                      "What starts and drives the softening: normal (paper-literal, Ma & Huang 2018: the normal "
                      "opening u alone, so a bond under a platen carries any moment until it breaks in shear, and "
                      "a large Softening coefficient is not the brittle bond) or peripheral (the peripheral stretch "
                      "u + beta_m R_bar |M_b|/(k_bar_n I), whose stress is the brittle check's T/A + beta_m |M_b| "
                      "R_bar/I: onset, softening and break follow it, the normal force and the bending moment "
                      "soften together, and Softening coefficient -> infinity gives the brittle bond; needs "
                      "Unloading = secant).");
    prm.declare_entry("Moment contribution factor", "1", Double(0., 1.),
                      "beta_bar_m: weight of the bending/twisting moments in the peripheral bond stresses: the "
                      "bending term in the tensile check of brittle bonds (Brittle = true) and in the peripheral stretch "
                      "(Softening onset = peripheral; with normal, a softening bond's onset follows the normal opening "
                      "alone), the twisting term in the 3D shear check.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  namespace
  {
    std::string
    str(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }
  } // namespace

  Material
  parse_material_parameters(dealii::ParameterHandler &prm)
  {
    Material m;
    prm.enter_subsection("Material");
    m.density = prm.get_double("Density");
    prm.enter_subsection("Contact");
    m.contact.contact_modulus = prm.get_double("Contact modulus");
    m.contact.stiffness_ratio = prm.get_double("Stiffness ratio");
    m.contact.friction        = prm.get_double("Friction coefficient");
    m.contact.normal_damping  = prm.get_double("Normal viscous damping");
    m.contact.shear_damping   = prm.get_double("Shear viscous damping");
    prm.leave_subsection();
    prm.enter_subsection("Bond");
    m.bond.modulus           = prm.get_double("Modulus");
    m.bond.stiffness_ratio   = prm.get_double("Stiffness ratio");
    m.bond.radius_multiplier = prm.get_double("Radius multiplier");
    m.bond.tensile_strength  = prm.get_double("Tensile strength");
    m.bond.shear_strength    = prm.get_double("Shear strength");
    const double beta        = prm.get_double("Softening coefficient");
    const bool   brittle     = prm.get_bool("Brittle");
    m.bond.unloading = prm.get("Unloading") == "elastic" ? UnloadingRule::elastic : UnloadingRule::secant;
    m.bond.bending_softening =
      prm.get("Bending softening") == "scaled" ? BendingSoftening::scaled : BendingSoftening::elastic;
    m.bond.moment_factor = prm.get_double("Moment contribution factor");
    m.bond.softening_onset =
      prm.get("Softening onset") == "peripheral" ? SofteningOnset::peripheral : SofteningOnset::normal;
    prm.leave_subsection();
    prm.leave_subsection();
    AssertThrow(m.bond.softening_onset == SofteningOnset::normal || m.bond.unloading == UnloadingRule::secant,
                dealii::ExcMessage("Material/Bond/Softening onset = peripheral with Material/Bond/Unloading = "
                                   "elastic: the peripheral stretch softens the normal force and the bending "
                                   "moment by one secant damage; set Unloading = secant, or Softening onset = "
                                   "normal."));

    AssertThrow(m.bond.tensile_strength > 0.,
                dealii::ExcMessage("Material/Bond/Tensile strength = " + str(m.bond.tensile_strength) +
                                   " Pa: must be > 0."));
    AssertThrow(m.bond.shear_strength > 0.,
                dealii::ExcMessage("Material/Bond/Shear strength = " + str(m.bond.shear_strength) +
                                   " Pa: must be > 0."));
    if (brittle)
      m.bond.softening = std::numeric_limits<double>::infinity();
    else
      {
        AssertThrow(beta >= BondMaterial::min_softening,
                    dealii::ExcMessage("Material/Bond/Softening coefficient = " + str(beta) +
                                       " is below the minimum " + str(BondMaterial::min_softening) +
                                       ": the bond would never break in tension. Use a value >= " +
                                       str(BondMaterial::min_softening) + ", or set Brittle = true for beta -> infinity."));
        m.bond.softening = beta;
      }
    return m;
  }

  void
  declare_dem_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("DEM");
    prm.declare_entry("Local damping", "0.7", Double(0., 0.99),
                      "alpha of PFC local (non-viscous) damping: F_d = -alpha |F| sign(v) per component.");
    prm.declare_entry("Time step safety factor", "0.8", Double(0.01, 1.),
                      "f_s in dt = f_s min sqrt(m/k) (PHYSICS.md 3.2).");
    prm.declare_entry("Time step", "0", Double(0.),
                      "Prescribed time step, s; 0 = automatic (recomputed from the current stiffnesses). "
                      "A prescribed step above the stable one stops the run.");
    prm.declare_entry("Verlet skin", "0.2", Double(0.01, 2.),
                      "Neighbour-list skin as a fraction of the mean particle radius.");
    prm.declare_entry("Stability check interval", "50", Integer(1, 100000),
                      "Steps between stability checks and time-step updates.");
    prm.declare_entry("Minimum parallel size", "4096", Integer(0),
                      "Fewer particles, contacts and bonds than this run on one thread whatever --threads says "
                      "(threads cost more than they give on small systems); results are bit-identical either "
                      "way. Tests lower it to make the threads take part.");
    prm.leave_subsection();
  }

  template <int dim>
  typename BondedAssembly<dim>::Settings
  parse_dem_settings(dealii::ParameterHandler &prm, const double thickness)
  {
    typename BondedAssembly<dim>::Settings s;
    s.thickness = thickness;
    prm.enter_subsection("DEM");
    s.local_damping    = prm.get_double("Local damping");
    s.time_step_safety = prm.get_double("Time step safety factor");
    s.skin_fraction    = prm.get_double("Verlet skin");
    s.check_interval   = prm.get_integer("Stability check interval");
    s.min_parallel_size = static_cast<std::size_t>(prm.get_integer("Minimum parallel size"));
    prm.leave_subsection();
    return s;
  }

  double
  parse_time_step(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("DEM");
    const double dt = prm.get_double("Time step");
    prm.leave_subsection();
    return dt;
  }

  void
  declare_packing_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Packing");
    prm.declare_entry("Minimum radius", "0.5e-3", Double(1e-9), "R_min of the uniform radius distribution, m.");
    prm.declare_entry("Radius ratio", "1.66", Double(1., 10.), "R_max/R_min.");
    prm.declare_entry("Porosity", "0.16", Double(0.12, 0.6),
                      "Target porosity (particle volume ignoring overlaps); random dense packings reach about "
                      "0.16 in 2D and 0.37 in 3D.");
    prm.declare_entry("Isotropic stress", "0.1e6", Double(0.), "Mean compressive stress installed before bonding, Pa (0: stress-free, to a contact strain of 1e-7; "
                      "a stress the bonds cannot hold when the vessel is removed is refused).");
    prm.declare_entry("Floater contacts", "3", Integer(0, 12),
                      "A particle with fewer contacts than this is a floater.");
    prm.declare_entry("Maximum floater fraction", "0.05", Double(0., 1.), "Accepted fraction of floaters.");
    prm.declare_entry("Bond gap tolerance", "0.05", Double(0., 1.),
                      "Bond every pair whose gap is below this fraction of the smaller radius.");
    prm.declare_entry("Seed", "1", Integer(0), "Random seed of the genesis.");
    prm.leave_subsection();
  }

  PackingParameters
  parse_packing_parameters(dealii::ParameterHandler &prm)
  {
    PackingParameters p;
    prm.enter_subsection("Packing");
    p.min_radius           = prm.get_double("Minimum radius");
    p.radius_ratio         = prm.get_double("Radius ratio");
    p.porosity             = prm.get_double("Porosity");
    p.isotropic_stress     = prm.get_double("Isotropic stress");
    p.min_contacts         = prm.get_integer("Floater contacts");
    p.max_floater_fraction = prm.get_double("Maximum floater fraction");
    p.bond_gap_tolerance   = prm.get_double("Bond gap tolerance");
    p.seed                 = prm.get_integer("Seed");
    prm.leave_subsection();
    return p;
  }

  template BondedAssembly<2>::Settings parse_dem_settings<2>(dealii::ParameterHandler &, double);
  template BondedAssembly<3>::Settings parse_dem_settings<3>(dealii::ParameterHandler &, double);

  std::string
  readable_message(const std::string &what)
  {
    // deal.II frames its messages with file/line/condition; keep the innermost
    // "Additional information" text, which names the entry, value and pattern
    const std::string key = "Additional information:";
    const auto        pos = what.rfind(key);
    if (pos == std::string::npos)
      return what;
    std::string body = what.substr(pos + key.size());
    const auto  end  = body.find("------");
    if (end != std::string::npos)
      body = body.substr(0, end);
    std::string out;
    bool        space = false;
    for (const char ch : body)
      {
        const bool ws = ch == ' ' || ch == '\n' || ch == '\t';
        if (ws)
          space = !out.empty();
        else
          {
            if (space)
              out += ' ';
            out += ch;
            space = false;
          }
      }
    return out;
  }
} // namespace DEM

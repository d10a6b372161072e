within;
package Modelica "Test scaffolding: the subset of the Modelica Standard Library 4.0 that CoulombFMU uses"
  extends Modelica.Icons.Package;
  // Every declaration below is copied from MSL 4.0 (modelica/ModelicaStandardLibrary, Modelica/Units.mo,
  // Modelica/Blocks/Interfaces.mo, Modelica/Constants.mo, Modelica/Icons.mo) with exactly its name,
  // quantity and unit; graphical annotations are left out. rumoca 0.10.2 does not ship the MSL, so the
  // tests load this file instead. Users load the real MSL 4.0.

  package Icons
    partial package Package "Icon for standard packages"
    end Package;
    partial package ExamplesPackage "Icon for packages containing runnable examples"
      extends Modelica.Icons.Package;
    end ExamplesPackage;
    partial package FunctionsPackage "Icon for packages containing functions"
      extends Modelica.Icons.Package;
    end FunctionsPackage;
    partial package InterfacesPackage "Icon for packages containing interfaces"
      extends Modelica.Icons.Package;
    end InterfacesPackage;
    partial model Example "Icon for runnable examples"
    end Example;
    partial function Function "Icon for functions"
    end Function;
  end Icons;

  package Units
    extends Modelica.Icons.Package;
    package SI
      extends Modelica.Icons.Package;
      type Angle = Real (
          final quantity="Angle",
          final unit="rad",
          displayUnit="deg");
      type Length = Real (final quantity="Length", final unit="m");
      type Position = Length;
      type Distance = Length (min=0);
      type Radius = Length(min=0);
      type Area = Real (final quantity="Area", final unit="m2");
      type Time = Real (final quantity="Time", final unit="s");
      type Duration = Time;
      type AngularVelocity = Real (
          final quantity="AngularVelocity",
          final unit="rad/s");
      type AngularAcceleration = Real (final quantity="AngularAcceleration", final unit="rad/s2");
      type Velocity = Real (final quantity="Velocity", final unit="m/s");
      type Acceleration = Real (final quantity="Acceleration", final unit="m/s2");
      type Mass = Real (
          quantity="Mass",
          final unit="kg",
          min=0);
      type MomentOfInertia = Real (final quantity="MomentOfInertia", final unit=
              "kg.m2");
      type Inertia = MomentOfInertia;
      type Force = Real (final quantity="Force", final unit="N");
      type Torque = Real (final quantity="Torque", final unit="N.m");
      type Energy = Real (final quantity="Energy", final unit="J");
      type Power = Real (final quantity="Power", final unit="W");
      type MassFlowRate = Real (quantity="MassFlowRate", final unit="kg/s");
      type ElectricCurrent = Real (final quantity="ElectricCurrent", final unit="A");
      type Current = ElectricCurrent;
      type ElectricCharge = Real (final quantity="ElectricCharge", final unit="C");
      type ElectricFieldStrength = Real (final quantity="ElectricFieldStrength",
            final unit="V/m");
      type ElectricPotential = Real (final quantity="ElectricPotential", final unit=
             "V");
      type Voltage = ElectricPotential;
      type Capacitance = Real (
          final quantity="Capacitance",
          final unit="F",
          min=0);
      type ElectricDipoleMoment = Real (final quantity="ElectricDipoleMoment",
            final unit="C.m");
      type CurrentDensity = Real (final quantity="CurrentDensity", final unit=
              "A/m2");
      type Permittivity = Real (
          final quantity="Permittivity",
          final unit="F/m",
          min=0);
      type Permeability = Real (final quantity="Permeability", final unit="H/m");
      type Irradiance = Real (final quantity="Irradiance", final unit="W/m2");
    end SI;
  end Units;

  package Blocks
    extends Modelica.Icons.Package;
    package Interfaces
      extends Modelica.Icons.InterfacesPackage;
      connector RealInput = input Real "'input Real' as connector";
      connector RealOutput = output Real "'output Real' as connector";
      connector BooleanOutput = output Boolean "'output Boolean' as connector";
    end Interfaces;
  end Blocks;

  package Math
    extends Modelica.Icons.Package;
    function asin "Inverse sine (-1 <= u <= 1)"
      extends Modelica.Icons.Function;
      input Real u "Independent variable";
      output Modelica.Units.SI.Angle y "Dependent variable y=asin(u)";
    algorithm
      y := asin(u);
    end asin;
  end Math;

  package Constants "Library of mathematical constants and constants of nature (e.g., pi, eps, R, sigma)"
    extends Modelica.Icons.Package;
    import Modelica.Units.SI;
    final constant Real pi = 2*Modelica.Math.asin(1.0); // 3.14159265358979;
    final constant SI.Velocity c=299792458 "Speed of light in vacuum";
    final constant SI.Acceleration g_n=9.80665
      "Standard acceleration of gravity on earth";
    final constant SI.ElectricCharge q = 1.602176634e-19 "Elementary charge";
    final constant Real mu_0(final unit="N/A2") = 4*pi*1.00000000055e-7 "Magnetic constant";
    final constant Real epsilon_0(final unit="F/m") = 1/(mu_0*c*c)
      "Electric constant";
  end Constants;
end Modelica;

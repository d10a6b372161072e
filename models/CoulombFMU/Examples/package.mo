within CoulombFMU;
package Examples "The SSP systems of ssp/ as Modelica models, with the same instance names, parameters and experiment"
  extends Modelica.Icons.ExamplesPackage;
  annotation (Documentation(info="<html>
<p>Each example is the system of the same name in <code>ssp/</code> (built from
<code>python/coulombfmu/cosim/systems/&lt;system&gt;.py</code>): the same instances (<code>craft1</code>,
<code>chg1</code>, <code>env</code>, ...), parameter values and connections, and the SSP's stop time and
communication step as <code>experiment(StopTime, Interval)</code>. Inputs that the SSP leaves
unconnected keep the FMU's start value; Modelica needs them bound, so each example binds them to that
value explicitly.</p>
</html>"));
end Examples;

within CoulombFMU;
package Components "One model per FMU, with the FMU's variable names, units, ranges and defaults"
  extends Modelica.Icons.Package;
  annotation (Documentation(info="<html>
<p>Each model mirrors the FMU of the same name (<code>fmus/&lt;Name&gt;/README.md</code> has the
variable table). A Modelica tool integrates the whole system as one DAE, where the FMUs are stepped
by a co-simulation master with inputs held over a communication step: the trajectories agree to the
coupling error of that step (<code>models/README.md</code> gives the measured differences).</p>
</html>"));
end Components;

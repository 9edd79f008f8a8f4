<?xml version="1.0"?>
<initialize name="cruise-fl350">
  <!-- 35,000 ft, M0.80, wings level, heading 150. Gear up and 600,000 lb: not here (JSBSim's
       initialize files carry no weight, fuel or gear) but in installation.toml
       [initial_condition.cruise-fl350], which fly applies to any script using this file
       (README.md, "Initial conditions and weight"). -->
  <latitude unit="DEG">   47.0  </latitude>
  <longitude unit="DEG"> 122.0  </longitude>
  <altitude unit="FT"> 35000.0 </altitude>
  <mach>                   0.80 </mach>
  <gamma unit="DEG">       0.0  </gamma>
  <phi unit="DEG">         0.0  </phi>
  <theta unit="DEG">       2.0  </theta>
  <psi unit="DEG">       150.0  </psi>
</initialize>

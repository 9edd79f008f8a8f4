<?xml version="1.0"?>
<initialize name="climb-10k">
  <!-- 10,000 ft, 250 kt calibrated, wings level, heading 150 (the plug-in trims pitch, elevator
       and throttle for level flight when asked to) -->
  <latitude unit="DEG">   47.0  </latitude>
  <longitude unit="DEG"> 122.0  </longitude>
  <altitude unit="FT"> 10000.0 </altitude>
  <vc unit="KTS">        250.0  </vc>
  <gamma unit="DEG">       0.0  </gamma>
  <phi unit="DEG">         0.0  </phi>
  <theta unit="DEG">       2.0  </theta>
  <psi unit="DEG">       150.0  </psi>
</initialize>

<?xml version="1.0"?>
<initialize name="rollout-140kt">
  <!-- On the runway (reset00's position and gear height) at a touchdown speed of 140 kt,
       wings level and the nose down: the moment after touchdown. -->
  <ubody unit="FT/SEC">  236.3  </ubody>
  <vbody unit="FT/SEC">    0.0  </vbody>
  <wbody unit="FT/SEC">    0.0  </wbody>
  <latitude unit="DEG">   47.0  </latitude>
  <longitude unit="DEG"> 122.0  </longitude>
  <phi unit="DEG">         0.0  </phi>
  <theta unit="DEG">       0.0  </theta>
  <psi unit="DEG">       150.0  </psi>
  <altitude unit="FT">    19.0  </altitude>
</initialize>

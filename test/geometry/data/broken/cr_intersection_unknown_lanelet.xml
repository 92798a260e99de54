<?xml version="1.0" ?>
<!-- intersection 7's incoming lists lanelet 8, which is not in the file -->
<commonRoad commonRoadVersion="2020a" timeStepSize="0.1" benchmarkID="TEST-1">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
  </lanelet>
  <intersection id="7">
    <incoming id="70">
      <incomingLanelet ref="1"/>
      <successorsStraight ref="8"/>
    </incoming>
  </intersection>
</commonRoad>

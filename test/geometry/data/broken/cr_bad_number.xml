<?xml version="1.0" ?>
<!-- lanelet 1 has a coordinate that is not a number -->
<commonRoad commonRoadVersion="2020a" timeStepSize="0.1" benchmarkID="TEST-4">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>1.2.3</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
  </lanelet>
</commonRoad>

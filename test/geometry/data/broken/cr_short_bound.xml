<?xml version="1.0" ?>
<!-- the left bound of lanelet 1 repeats one point: a single distinct point is left -->
<commonRoad commonRoadVersion="2018b" timeStepSize="0.1" benchmarkID="TEST-2">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>0</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
  </lanelet>
</commonRoad>

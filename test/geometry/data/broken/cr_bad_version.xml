<?xml version="1.0" ?>
<!-- an unsupported format version -->
<commonRoad commonRoadVersion="2017a" timeStepSize="0.1" benchmarkID="TEST-3">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
  </lanelet>
</commonRoad>

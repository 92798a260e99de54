<?xml version="1.0" ?>
<!-- Handmade CommonRoad 2020a degenerate bounds: 1 -> 2 -> 3 along x (y 0..3.5). 2's left bound
     loops over itself (its segments 1 and 3 cross: 50,3.5 -> 70,6 -> 60,6 -> 80,3 -> 100,3.5);
     3's right bound ends with a hook (150,0 -> 149,4) that bends back across its left bound, so
     its outline crosses itself: cleaned by dropping that last point. -->
<commonRoad commonRoadVersion="2020a" timeStepSize="0.1" benchmarkID="ZAM_Degenerate-1_1_T-1" author="arbiter" affiliation="arbiter tests" source="handmade" date="2026-12-15">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
    <successor ref="2"/>
    <laneletType>urban</laneletType>
  </lanelet>
  <lanelet id="2">
    <leftBound><point><x>50</x><y>3.5</y></point><point><x>70</x><y>6</y></point><point><x>60</x><y>6</y></point><point><x>80</x><y>3</y></point><point><x>100</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>50</x><y>0</y></point><point><x>100</x><y>0</y></point></rightBound>
    <predecessor ref="1"/>
    <successor ref="3"/>
    <laneletType>urban</laneletType>
  </lanelet>
  <lanelet id="3">
    <leftBound><point><x>100</x><y>3.5</y></point><point><x>150</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>100</x><y>0</y></point><point><x>150</x><y>0</y></point><point><x>149</x><y>4</y></point></rightBound>
    <predecessor ref="2"/>
    <laneletType>urban</laneletType>
  </lanelet>
</commonRoad>

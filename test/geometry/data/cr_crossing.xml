<?xml version="1.0" encoding="UTF-8"?>
<!-- Handmade CommonRoad 2020a crossing for the traffic-rule tests (test/geometry/traffic_rules_test.cpp).
     Eastbound lane 1 -> 2 -> 3 (y -3.5..0) with a priority-road sign (306); northbound lane
     11 -> 12 -> 13 (x 0..3.5) with a stop sign (206) on a stop line at y = -6; westbound lane
     21 -> 22 -> 23 (y 0..3.5) with traffic light 200 (cycle 30 s green, 3 s yellow, 27 s red,
     offset 10 s); crosswalk 50 over lane 3 at x 10..13. The intersection lanelets 2, 12, 22 span
     -5..5. Intersection 300: incoming 302 (from the south) is left of... its isLeftOf names 301
     (from the west), as seen from the south; incoming 303 (from the east). -->
<commonRoad timeStepSize="0.1" commonRoadVersion="2020a" author="arbiter" affiliation="arbiter tests" source="handmade" benchmarkID="ZAM_Crossing-1_1_T-1" date="2026-12-15">
  <lanelet id="1">
    <leftBound>
      <point>
        <x>-50</x>
        <y>0</y>
      </point>
      <point>
        <x>-5</x>
        <y>0</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>-50</x>
        <y>-3.5</y>
      </point>
      <point>
        <x>-5</x>
        <y>-3.5</y>
      </point>
    </rightBound>
    <successor ref="2"/>
    <laneletType>urban</laneletType>
    <trafficSignRef ref="100"/>
  </lanelet>
  <lanelet id="2">
    <leftBound>
      <point>
        <x>-5</x>
        <y>0</y>
      </point>
      <point>
        <x>5</x>
        <y>0</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>-5</x>
        <y>-3.5</y>
      </point>
      <point>
        <x>5</x>
        <y>-3.5</y>
      </point>
    </rightBound>
    <predecessor ref="1"/>
    <successor ref="3"/>
    <laneletType>intersection</laneletType>
  </lanelet>
  <lanelet id="3">
    <leftBound>
      <point>
        <x>5</x>
        <y>0</y>
      </point>
      <point>
        <x>50</x>
        <y>0</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>5</x>
        <y>-3.5</y>
      </point>
      <point>
        <x>50</x>
        <y>-3.5</y>
      </point>
    </rightBound>
    <predecessor ref="2"/>
    <laneletType>urban</laneletType>
  </lanelet>
  <lanelet id="11">
    <leftBound>
      <point>
        <x>0</x>
        <y>-50</y>
      </point>
      <point>
        <x>0</x>
        <y>-5</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>3.5</x>
        <y>-50</y>
      </point>
      <point>
        <x>3.5</x>
        <y>-5</y>
      </point>
    </rightBound>
    <successor ref="12"/>
    <laneletType>urban</laneletType>
    <stopLine>
      <point>
        <x>0</x>
        <y>-6</y>
      </point>
      <point>
        <x>3.5</x>
        <y>-6</y>
      </point>
      <lineMarking>solid</lineMarking>
      <trafficSignRef ref="101"/>
    </stopLine>
  </lanelet>
  <lanelet id="12">
    <leftBound>
      <point>
        <x>0</x>
        <y>-5</y>
      </point>
      <point>
        <x>0</x>
        <y>5</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>3.5</x>
        <y>-5</y>
      </point>
      <point>
        <x>3.5</x>
        <y>5</y>
      </point>
    </rightBound>
    <predecessor ref="11"/>
    <successor ref="13"/>
    <laneletType>intersection</laneletType>
  </lanelet>
  <lanelet id="13">
    <leftBound>
      <point>
        <x>0</x>
        <y>5</y>
      </point>
      <point>
        <x>0</x>
        <y>50</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>3.5</x>
        <y>5</y>
      </point>
      <point>
        <x>3.5</x>
        <y>50</y>
      </point>
    </rightBound>
    <predecessor ref="12"/>
    <laneletType>urban</laneletType>
  </lanelet>
  <lanelet id="21">
    <leftBound>
      <point>
        <x>50</x>
        <y>0</y>
      </point>
      <point>
        <x>5</x>
        <y>0</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>50</x>
        <y>3.5</y>
      </point>
      <point>
        <x>5</x>
        <y>3.5</y>
      </point>
    </rightBound>
    <successor ref="22"/>
    <laneletType>urban</laneletType>
    <trafficLightRef ref="200"/>
  </lanelet>
  <lanelet id="22">
    <leftBound>
      <point>
        <x>5</x>
        <y>0</y>
      </point>
      <point>
        <x>-5</x>
        <y>0</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>5</x>
        <y>3.5</y>
      </point>
      <point>
        <x>-5</x>
        <y>3.5</y>
      </point>
    </rightBound>
    <predecessor ref="21"/>
    <successor ref="23"/>
    <laneletType>intersection</laneletType>
  </lanelet>
  <lanelet id="23">
    <leftBound>
      <point>
        <x>-5</x>
        <y>0</y>
      </point>
      <point>
        <x>-50</x>
        <y>0</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>-5</x>
        <y>3.5</y>
      </point>
      <point>
        <x>-50</x>
        <y>3.5</y>
      </point>
    </rightBound>
    <predecessor ref="22"/>
    <laneletType>urban</laneletType>
  </lanelet>
  <lanelet id="50">
    <leftBound>
      <point>
        <x>10</x>
        <y>-5</y>
      </point>
      <point>
        <x>10</x>
        <y>2</y>
      </point>
    </leftBound>
    <rightBound>
      <point>
        <x>13</x>
        <y>-5</y>
      </point>
      <point>
        <x>13</x>
        <y>2</y>
      </point>
    </rightBound>
    <laneletType>crosswalk</laneletType>
  </lanelet>
  <trafficSign id="100">
    <trafficSignElement>
      <trafficSignID>306</trafficSignID>
    </trafficSignElement>
    <position>
      <point>
        <x>-8</x>
        <y>-5</y>
      </point>
    </position>
  </trafficSign>
  <trafficSign id="101">
    <trafficSignElement>
      <trafficSignID>206</trafficSignID>
    </trafficSignElement>
    <position>
      <point>
        <x>5</x>
        <y>-7</y>
      </point>
    </position>
  </trafficSign>
  <trafficLight id="200">
    <cycle>
      <cycleElement>
        <duration>300</duration>
        <color>green</color>
      </cycleElement>
      <cycleElement>
        <duration>30</duration>
        <color>yellow</color>
      </cycleElement>
      <cycleElement>
        <duration>270</duration>
        <color>red</color>
      </cycleElement>
      <timeOffset>100</timeOffset>
    </cycle>
    <position>
      <point>
        <x>6</x>
        <y>5</y>
      </point>
    </position>
    <direction>all</direction>
    <active>true</active>
  </trafficLight>
  <intersection id="300">
    <incoming id="301">
      <incomingLanelet ref="1"/>
      <successorsStraight ref="2"/>
    </incoming>
    <incoming id="302">
      <incomingLanelet ref="11"/>
      <successorsStraight ref="12"/>
      <isLeftOf ref="301"/>
    </incoming>
    <incoming id="303">
      <incomingLanelet ref="21"/>
      <successorsStraight ref="22"/>
    </incoming>
    <crossing>
      <crossingLanelet ref="50"/>
    </crossing>
  </intersection>
</commonRoad>

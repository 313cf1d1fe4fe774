<?xml version="1.0" encoding="UTF-8"?>
<!-- One 4.0 m lane per direction at 13.89 m/s (50 km/h). Separate edges per direction with the
     default spread put each lane centre half a lane width right of the edge axis (right-hand
     traffic): southbound x = -2, northbound x = +2, eastbound y = -2, westbound y = +2.
     The through road (priority 2) has the right of way over the stem (priority 1). -->
<edges>
    <edge id="top_in" from="top" to="C" priority="2" numLanes="1" speed="13.89" width="4.0"/>
    <edge id="top_out" from="C" to="top" priority="2" numLanes="1" speed="13.89" width="4.0"/>
    <edge id="bottom_in" from="bottom" to="C" priority="2" numLanes="1" speed="13.89" width="4.0"/>
    <edge id="bottom_out" from="C" to="bottom" priority="2" numLanes="1" speed="13.89" width="4.0"/>
    <edge id="left_in" from="left" to="C" priority="1" numLanes="1" speed="13.89" width="4.0"/>
    <edge id="left_out" from="C" to="left" priority="1" numLanes="1" speed="13.89" width="4.0"/>
</edges>

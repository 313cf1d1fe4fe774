<?xml version="1.0" encoding="UTF-8"?>
<!-- The built-in T-junction, modelled on the CARLA Town01 junction used by the relevance paper.
     Junction centre at (0, 0); through road along the y axis; the stem ("left") joins from -x.
     Rebuild the network with `make map` (see README). -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority"/>
    <node id="top" x="0.0" y="300.0" type="dead_end"/>
    <node id="bottom" x="0.0" y="-300.0" type="dead_end"/>
    <node id="left" x="-300.0" y="0.0" type="dead_end"/>
</nodes>

<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba: mitsuba/cornell_spheres
     Whitted's classic in Mitsuba's Cornell box: the box, light, camera and film of
     cornell_box.xml (mi.cornell_box()), its two boxes replaced by a mirror sphere (conductor,
     a perfect mirror) at the back left and a glass sphere (dielectric, ior 1.5) at the front
     right, both resting on the floor. The integrator is whitted in Mitsuba's units: a path
     tracer adds what Whitted leaves out here, the light between the walls (colour bleeding)
     and the caustic of the glass sphere on the floor (scripts/any_scene.py shows both). -->
<scene version="3.0.0">
    <default name="width" value="256"/>
    <default name="height" value="256"/>
    <default name="spp" value="64"/>
    <default name="max_depth" value="8"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <!-- Sensor -->
    <sensor type="perspective" id="sensor">
        <string name="fov_axis" value="smaller"/>
        <float name="near_clip" value="0.001"/>
        <float name="far_clip" value="100.0"/>
        <float name="focus_distance" value="1000"/>
        <float name="fov" value="39.3077"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.90" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="gaussian"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
        </film>
    </sensor>

    <!-- BSDFs -->
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.105421, 0.37798, 0.076425"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.570068, 0.0430135, 0.0443706"/>
    </bsdf>

    <!-- Light: a 0.46 x 0.38 rectangle just under the ceiling, facing down -->
    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.23" y="0.19" z="0.19"/>
            <rotate x="1" y="0" z="0" angle="90"/>
            <translate x="0.0" y="0.99" z="0.01"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>

    <!-- Shapes -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" y="0" z="0" angle="-90"/>
            <translate x="0.0" y="-1.0" z="0.0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <rotate x="1" y="0" z="0" angle="90"/>
            <translate x="0.0" y="1.0" z="0.0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <translate x="0.0" y="0.0" z="-1.0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="green-wall">
        <transform name="to_world">
            <rotate x="0" y="1" z="0" angle="-90"/>
            <translate x="1.0" y="0.0" z="0.0"/>
        </transform>
        <ref id="green"/>
    </shape>
    <shape type="rectangle" id="red-wall">
        <transform name="to_world">
            <rotate x="0" y="1" z="0" angle="90"/>
            <translate x="-1.0" y="0.0" z="0.0"/>
        </transform>
        <ref id="red"/>
    </shape>
    <!-- The mirror sphere, back left, and the glass sphere, front right, both on the floor -->
    <shape type="sphere" id="mirror-sphere">
        <point name="center" x="-0.42" y="-0.65" z="-0.3"/>
        <float name="radius" value="0.35"/>
        <bsdf type="conductor"/>
    </shape>
    <shape type="sphere" id="glass-sphere">
        <point name="center" x="0.42" y="-0.65" z="0.3"/>
        <float name="radius" value="0.35"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>
</scene>

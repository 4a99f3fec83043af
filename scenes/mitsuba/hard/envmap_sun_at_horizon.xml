<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: an environment map whose sun sits exactly on the horizon
     (scenes/textures/sun_horizon.exr: a lat-long sky, a sun of radiance ~2000 centred on the
     horizon, its lower half below it). The camera looks toward the sun over a large diffuse floor:
     the floor receives the sun at grazing incidence (n.l -> 0, and below 0 for the sun's lower
     half, which the emitter still samples), a diffuse and a rough-plastic sphere are lit from the
     side (their terminators face the camera), and the sky and the sun's lower half show past the
     floor's edge. It must render finite everywhere, no NaN where the light grazes, and equal in
     expectation Mitsuba's direct with bsdf_samples 0 (every surface is smooth: Whitted has no
     branch here, and its light sampling is direct's). tests/test_mitsuba_hard_cases.py checks it. -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="16"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <!-- the sun's direction: u = 0.369 of the map, atan2(x, -z) = 133 deg: (0.731, 0, 0.682) -->
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="-2.92, 1.0, -2.73" target="0.73, 0.25, 0.68" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
    </sensor>

    <emitter type="envmap">
        <string name="filename" value="../../textures/sun_horizon.exr"/>
    </emitter>

    <!-- the floor, y = 0, 200 x 200: its edge 100 away, 0.6 deg below the horizon seen from y = 1 -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="100"/> <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="diffuse_ball">
        <point name="center" x="0.2" y="0.5" z="-0.6"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.3, 0.2"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="plastic_ball">
        <point name="center" x="-0.6" y="0.4" z="0.4"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughplastic">
            <float name="alpha" value="0.15"/>
            <rgb name="diffuse_reflectance" value="0.2, 0.4, 0.7"/>
        </bsdf>
    </shape>
</scene>

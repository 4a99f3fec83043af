<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: a point light inside a sphere of Mitsuba's mask (opacity 0.3 over a
     diffuse). In Mitsuba's units with shadow_mode "tinted" a shadow ray walks through null lobes,
     and the mask's is eval_null_transmission = 1 - opacity = 0.7: every shadow ray from outside
     crosses the sphere exactly once (the light is at its centre), so everything outside is lit by
     0.7 of the light, and a pixel that sees the floor or the wall (not through the sphere) is
     0.7 x the same pixel of the scene without the sphere, to float precision. The sphere itself
     shows 0.7^2 of what lies behind it and no light of its own (its diffuse faces outward, the
     light is inside). tests/test_mitsuba_hard_cases.py checks it. -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <string name="shadow_mode" value="tinted"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 2.5, 1" target="0, 0.6, -5" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>

    <emitter type="point">
        <point name="position" x="0" y="1.2" z="-5"/>
        <rgb name="intensity" value="12, 10, 8"/>
    </emitter>

    <!-- the floor, y = 0 -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="10"/> <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
        </bsdf>
    </shape>

    <!-- the wall, z = -9 -->
    <shape type="rectangle" id="wall">
        <transform name="to_world">
            <scale value="10"/> <translate z="-9"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.5, 0.7"/>
        </bsdf>
    </shape>

    <!-- the mask sphere around the light -->
    <shape type="sphere" id="lantern">
        <point name="center" x="0" y="1.2" z="-5"/>
        <float name="radius" value="1"/>
        <bsdf type="mask">
            <float name="opacity" value="0.3"/>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.8, 0.4, 0.2"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: two parallel mirrors, one of them half pass-through (a binary tree of branches): energy must fall with depth -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="8"/>

    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="0.2"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="1, 0, -2" up="0, 1, 0"/>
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
        <point name="position" x="0" y="3" z="0"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- mirror at x = -2, facing +x -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1000"/> <rotate y="1" angle="90"/> <translate x="-2"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.25, 0.2, 0.15"/>
            <rgb name="specular_reflectance" value="0"/>
            <rgb name="reflectivity" value="0.6"/>
        </bsdf>
    </shape>

    <!-- semi-transparent mirror at x = 2, facing -x -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1000"/> <rotate y="1" angle="-90"/> <translate x="2"/>
        </transform>
        <bsdf type="passthrough">
            <rgb name="transmittance" value="0.3"/>
            <bsdf type="phong">
                <rgb name="diffuse_reflectance" value="0.15, 0.2, 0.25"/>
                <rgb name="specular_reflectance" value="0"/>
                <rgb name="reflectivity" value="0.7"/>
            </bsdf>
        </bsdf>
    </shape>

    <!-- a dim wall beyond the semi-transparent mirror, x = 4 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1000"/> <rotate y="1" angle="-90"/> <translate x="4"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.05, 0.05, 0.05"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>
</scene>

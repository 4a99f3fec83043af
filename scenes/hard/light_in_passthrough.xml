<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: the point light at the centre of a pass-through sphere: everything outside is lit through one surface (T) -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="0.2"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="0, -0.3, -8" up="0, 1, 0"/>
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
        <point name="position" x="0" y="0.5" z="-8"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the floor, y = -2 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="30"/> <rotate x="1" angle="-90"/> <translate y="-2"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.5, 0.5"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- the wall, z = -14 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="30"/> <translate z="-14"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.3, 0.5, 0.7"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- the pass-through sphere around the light -->
    <shape type="sphere" id="lantern">
        <point name="center" x="0" y="0.5" z="-8"/>
        <float name="radius" value="1.5"/>
        <bsdf type="passthrough">
            <rgb name="transmittance" value="0.7, 0.5, 0.3"/>
            <bsdf type="phong">
                <rgb name="diffuse_reflectance" value="0.6, 0.4, 0.2"/>
                <rgb name="specular_reflectance" value="0"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>

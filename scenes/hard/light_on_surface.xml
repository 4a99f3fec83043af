<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: the point light exactly on the wall, at the point the centre pixel sees (33 x 33): distance 0, n.l = 0 -->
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
            <lookat origin="0, 0, 0" target="0, 0, -10" up="0, 1, 0"/>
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
        <point name="position" x="0" y="0" z="-10"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the wall, z = -10: the light lies in its plane -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <translate z="-10"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.5, 0.5"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="20"/>
        </bsdf>
    </shape>

    <!-- the floor, y = -2 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <rotate x="1" angle="-90"/> <translate y="-2"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.4, 0.5, 0.6"/>
            <rgb name="specular_reflectance" value="0.5"/>
            <float name="exponent" value="20"/>
        </bsdf>
    </shape>

    <!-- a sphere between the light and the camera: lit from behind, its shadow on the floor -->
    <shape type="sphere">
        <point name="center" x="1.5" y="-1" z="-7"/>
        <float name="radius" value="1"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.9, 0.3, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="30"/>
        </bsdf>
    </shape>
</scene>

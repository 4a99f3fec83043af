<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: spheres of radius 1e-6 on the optical axis: at most the centre pixel (odd sizes) sees them -->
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
            <lookat origin="0, 0, 0" target="0, 0, -1" up="0, 1, 0"/>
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
        <point name="position" x="2" y="3" z="0"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the wall, z = -12 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <translate z="-12"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.5, 0.5"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- a tiny opaque sphere on the axis -->
    <shape type="sphere">
        <point name="center" x="0" y="0" z="-10"/>
        <float name="radius" value="1e-6"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.9, 0.1, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="20"/>
        </bsdf>
    </shape>

    <!-- a tiny glass sphere on the axis, in front of it -->
    <shape type="sphere">
        <point name="center" x="0" y="0" z="-5"/>
        <float name="radius" value="1e-6"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/>
        </bsdf>
    </shape>
</scene>

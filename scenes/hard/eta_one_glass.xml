<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: index-matched glass (int_ior = ext_ior = 1.5): F = 0, rays go straight on, as if there were no glass -->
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
            <lookat origin="0.1, 0, 0" target="0.1, -0.2, -1" up="0, 1, 0"/>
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
        <point name="position" x="3" y="6" z="-2"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <bsdf type="phong" id="pattern">
        <texture type="checker3d" name="diffuse_reflectance">
            <string name="axes" value="xy"/>
            <string name="rounding" value="floor"/>
            <float name="scale" value="0.7"/>
            <rgb name="color0" value="0.8, 0.8, 0.8"/>
            <rgb name="color1" value="0.2, 0.2, 0.6"/>
        </texture>
        <rgb name="specular_reflectance" value="0.5"/>
        <float name="exponent" value="20"/>
    </bsdf>

    <!-- the wall, z = -14, a checker -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="30"/> <translate z="-14"/>
        </transform>
        <ref id="pattern"/>
    </shape>

    <!-- the floor, y = -2 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="30"/> <rotate x="1" angle="-90"/> <translate y="-2"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.45, 0.4"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- an opaque sphere behind the glass -->
    <shape type="sphere">
        <point name="center" x="-1.2" y="-1" z="-10"/>
        <float name="radius" value="1"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.9, 0.2, 0.2"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="40"/>
        </bsdf>
    </shape>

    <!-- the index-matched glass sphere, in front of everything -->
    <shape type="sphere" id="glass">
        <point name="center" x="0.3" y="-0.6" z="-7"/>
        <float name="radius" value="1.6"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.5"/>
        </bsdf>
    </shape>
</scene>

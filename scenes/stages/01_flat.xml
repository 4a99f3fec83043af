<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba: 01_flat
     Stage 1 of 13: object colours only: no light, ambient 1 (the scene before lighting). -->
<scene version="3.0.0">
    <default name="width" value="512"/>
    <default name="height" value="512"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="1"/>
        <boolean name="shadows" value="false"/>
        <string name="shadow_mode" value="opaque"/>
    </integrator>

    <sensor type="perspective" id="camera">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="0, -0.22, -1" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <!-- spp = n x n rays per pixel at the centres of an n x n grid of sub-cells -->
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>

    <bsdf type="phong" id="floor">
        <rgb name="diffuse_reflectance" value="0.6, 0.6, 0.6"/>
        <rgb name="specular_reflectance" value="0"/>
        <float name="exponent" value="50"/>
    </bsdf>

    <bsdf type="phong" id="big">
        <rgb name="diffuse_reflectance" value="0.1, 0.2, 0.9"/>
        <rgb name="specular_reflectance" value="0"/>
        <float name="exponent" value="50"/>
    </bsdf>

    <bsdf type="phong" id="red">
        <rgb name="diffuse_reflectance" value="0.9, 0.1, 0.1"/>
        <rgb name="specular_reflectance" value="0"/>
        <float name="exponent" value="50"/>
    </bsdf>

    <!-- The floor, y = -15 -->
    <shape type="rectangle" id="floor_plane">
        <transform name="to_world">
            <scale x="25" y="95" z="1"/> <rotate x="1" angle="-90"/> <translate x="0" y="-15" z="-105"/>
        </transform>
        <ref id="floor"/>
    </shape>

    <!-- The big sphere -->
    <shape type="sphere" id="big_sphere">
        <point name="center" x="-3" y="-2" z="-120"/>
        <float name="radius" value="13"/>
        <ref id="big"/>
    </shape>

    <!-- A small red sphere -->
    <shape type="sphere" id="red_sphere">
        <point name="center" x="-19" y="-11" z="-95"/>
        <float name="radius" value="4"/>
        <ref id="red"/>
    </shape>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba: 09_checker
     Stage 9 of 13: a side wall with the brief's procedural pattern ((int(y) + int(z)) % 2). -->
<scene version="3.0.0">
    <default name="width" value="512"/>
    <default name="height" value="512"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>
    <!-- What a learner turns, with -D NAME=VALUE (docs/course.md) -->
    <default name="light_x" value="15"/>
    <default name="light_y" value="20"/>
    <default name="light_z" value="-20"/>
    <default name="light_intensity" value="1"/>
    <default name="exponent" value="50"/>
    <default name="reflectivity" value="0.8"/>
    <default name="ior" value="1.5"/>

    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="0.2"/>
        <boolean name="shadows" value="true"/>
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

    <emitter type="point" id="light">
        <point name="position" x="$light_x" y="$light_y" z="$light_z"/>
        <rgb name="intensity" value="$light_intensity"/>
    </emitter>

    <!-- The brief's planar floor mapping: s = (x - a1) / (a2 - a1), t = (z - b1) / (b2 - b1) -->
    <bsdf type="phong" id="floor">
        <texture type="planar" name="diffuse_reflectance">
            <string name="axes" value="xz"/>
            <point name="min" x="-25" y="-200" z="0"/>
            <point name="max" x="-5" y="-180" z="0"/>
            <string name="filename" value="../textures/floor.png"/>
        </texture>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>

    <bsdf type="phong" id="big">
        <rgb name="diffuse_reflectance" value="0.15, 0.15, 0.15"/>
        <rgb name="specular_reflectance" value="1"/>
        <float name="exponent" value="$exponent"/>
        <rgb name="reflectivity" value="$reflectivity"/>
    </bsdf>

    <bsdf type="phong" id="red">
        <rgb name="diffuse_reflectance" value="0.9, 0.1, 0.1"/>
        <rgb name="specular_reflectance" value="1"/>
        <float name="exponent" value="$exponent"/>
    </bsdf>

    <bsdf type="phong" id="orange">
        <rgb name="diffuse_reflectance" value="1, 0.5, 0"/>
        <rgb name="specular_reflectance" value="1"/>
        <float name="exponent" value="$exponent"/>
    </bsdf>

    <!-- Glass: black itself, all its look from the Fresnel-weighted reflected and refracted rays -->
    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="$ior"/>
        <float name="ext_ior" value="1.0"/>
    </bsdf>

    <!-- The brief's procedural pattern: ((int(y) + int(z)) % 2 == 0) ? black : (0.8, 0, 0.8) -->
    <bsdf type="phong" id="pattern">
        <texture type="checker3d" name="diffuse_reflectance">
            <string name="axes" value="yz"/>
            <string name="rounding" value="trunc"/>
        </texture>
        <rgb name="specular_reflectance" value="0"/>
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

    <!-- The orange cube: six rectangles, each reaching 1e-5 past the edges so that no ray slips between two -->
    <!-- cube face +z -->
    <shape type="rectangle" id="cube_front">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <translate z="1"/> <scale value="4"/> <rotate y="1" angle="30"/> <translate x="13" y="-11" z="-95"/>
        </transform>
        <ref id="orange"/>
    </shape>
    <!-- cube face -z -->
    <shape type="rectangle" id="cube_back">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="180"/> <translate z="-1"/> <scale value="4"/> <rotate y="1" angle="30"/> <translate x="13" y="-11" z="-95"/>
        </transform>
        <ref id="orange"/>
    </shape>
    <!-- cube face +x -->
    <shape type="rectangle" id="cube_right">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="90"/> <translate x="1"/> <scale value="4"/> <rotate y="1" angle="30"/> <translate x="13" y="-11" z="-95"/>
        </transform>
        <ref id="orange"/>
    </shape>
    <!-- cube face -x -->
    <shape type="rectangle" id="cube_left">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="-90"/> <translate x="-1"/> <scale value="4"/> <rotate y="1" angle="30"/> <translate x="13" y="-11" z="-95"/>
        </transform>
        <ref id="orange"/>
    </shape>
    <!-- cube face +y -->
    <shape type="rectangle" id="cube_top">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate x="1" angle="-90"/> <translate y="1"/> <scale value="4"/> <rotate y="1" angle="30"/> <translate x="13" y="-11" z="-95"/>
        </transform>
        <ref id="orange"/>
    </shape>
    <!-- cube face -y -->
    <shape type="rectangle" id="cube_bottom">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate x="1" angle="90"/> <translate y="-1"/> <scale value="4"/> <rotate y="1" angle="30"/> <translate x="13" y="-11" z="-95"/>
        </transform>
        <ref id="orange"/>
    </shape>

    <!-- The glass sphere -->
    <shape type="sphere" id="glass_sphere">
        <point name="center" x="3" y="-10" z="-60"/>
        <float name="radius" value="5"/>
        <ref id="glass"/>
    </shape>

    <!-- The side wall, x = -25, with the procedural pattern -->
    <shape type="rectangle" id="side_wall">
        <transform name="to_world">
            <scale x="70" y="12.5" z="1"/> <rotate y="1" angle="90"/> <translate x="-25" y="-2.5" z="-130"/>
        </transform>
        <ref id="pattern"/>
    </shape>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: a scene 10000 times larger: the scale-1 scene with every coordinate multiplied by 10000 (spawned-ray offsets, shadow acne) -->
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
        <float name="near_clip" value="100"/>
        <float name="far_clip" value="100000000"/>
        <transform name="to_world">
            <lookat origin="0, 20000, 20000" target="0, 5000, -60000" up="0, 1, 0"/>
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
        <point name="position" x="30000" y="60000" z="-20000"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the floor, y = 0 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="100000"/> <rotate x="1" angle="-90"/> <translate z="-60000"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.5, 0.5"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- a sphere resting on the floor (they touch at one point) -->
    <shape type="sphere">
        <point name="center" x="0" y="10000" z="-60000"/>
        <float name="radius" value="10000"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.9, 0.3, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="40"/>
        </bsdf>
    </shape>

    <!-- a mirror sphere -->
    <shape type="sphere">
        <point name="center" x="-25000" y="12000" z="-70000"/>
        <float name="radius" value="12000"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.1, 0.1, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="80"/>
            <rgb name="reflectivity" value="0.8"/>
        </bsdf>
    </shape>

    <!-- a glass sphere -->
    <shape type="sphere">
        <point name="center" x="22000" y="8000" z="-50000"/>
        <float name="radius" value="8000"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/>
        </bsdf>
    </shape>

    <!-- a pass-through sphere -->
    <shape type="sphere">
        <point name="center" x="12000" y="5000" z="-30000"/>
        <float name="radius" value="5000"/>
        <bsdf type="passthrough">
            <rgb name="transmittance" value="0.3, 0.7, 0.3"/>
            <bsdf type="phong">
                <rgb name="diffuse_reflectance" value="0.1, 0.5, 0.1"/>
                <rgb name="specular_reflectance" value="1"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: Phong exponents 1e4 (left: a highlight only where r.v ~ 1) and 1e-3 (right: ks wherever r.v > 0, 0 where r.v <= 0) -->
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
        <point name="position" x="-1.9411745827530793" y="0" z="-9"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the wall's left part, z = -10, x < 0.37, exponent 1e4: the mirror point of the light is seen by pixel (16, 8) at 33 x 33 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="10" y="10" z="1"/> <translate x="-9.63" z="-10"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.4, 0.4, 0.4"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="1e4"/>
        </bsdf>
    </shape>

    <!-- the right part, x > 0.37, exponent 1e-3: the curve r.v = 0 crosses it -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="10" y="10" z="1"/> <translate x="10.37" z="-10"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.4, 0.4, 0.4"/>
            <rgb name="specular_reflectance" value="0.5"/>
            <float name="exponent" value="1e-3"/>
        </bsdf>
    </shape>
</scene>

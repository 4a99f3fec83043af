<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: microfacet roughness near 1 (alpha 1.0: the widest microfacet lobes, shadowing-masking G far from 1 at grazing angles).
     A roughconductor (gold) sphere, a roughplastic sphere and a roughplastic floor, all of
     alpha 1.0, under an area light (a rectangle of radiance 5 above), a point light and a dim
     constant sky. Whitted has no branch here (every lobe is glossy or diffuse): its image is the
     local term, eval() toward each light, and must be finite and equal in expectation Mitsuba's
     direct with bsdf_samples 0. tests/test_mitsuba_hard_cases.py checks it. -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="16"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
    </sensor>

    <emitter type="constant">
        <rgb name="radiance" value="0.2, 0.25, 0.3"/>
    </emitter>

    <emitter type="point">
        <point name="position" x="-2" y="3" z="2"/>
        <rgb name="intensity" value="6"/>
    </emitter>

    <!-- the area light: 2 x 2 at y = 3, facing down -->
    <shape type="rectangle" id="lamp">
        <transform name="to_world">
            <rotate x="1" angle="90"/> <translate x="1" y="3" z="0.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="5"/>
        </emitter>
    </shape>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="10"/> <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="roughplastic">
            <float name="alpha" value="1.0"/>
            <rgb name="diffuse_reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="gold_ball">
        <point name="center" x="-0.7" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <float name="alpha" value="1.0"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="plastic_ball">
        <point name="center" x="0.7" y="0.5" z="0.3"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughplastic">
            <float name="alpha" value="1.0"/>
            <rgb name="diffuse_reflectance" value="0.1, 0.3, 0.6"/>
        </bsdf>
    </shape>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: a lamp seen directly, in a mirror and through glass, in Mitsuba's
     radiometry. Every surface is a horizontal plane, so a ray keeps its angle to the vertical
     (cos = |d.y|) through every bounce and each pixel is L times a product of Fresnel weights:
     - upper left: the lamp (a ceiling of radiance L = 3, 2, 1 at y = 2, facing down) directly: L;
     - lower left: the lamp in the mirror floor (a conductor, eta 0.143, 0.374, 1.442 and
       k 3.983, 2.385, 1.603, at y = -1): R(cos) L;
     - upper right: through the glass slab (dielectric 1.5, y from 1 to 1.2, x > 0): in Radiance
       mode entering weighs (1 - F) / eta^2 and leaving (1 - F) eta^2 (the same F both ways: the
       inside angle is the outside one refracted), so the straight path gives (1 - F)^2 L and each
       pair of reflections inside (F^2) one more, displaced, copy; with the slab's outside
       reflection sent down to the mirror and back, max_depth 6 sums exactly the paths of at most
       6 surface hits (the lamp counting one);
     - lower right: the mirror's image of the lamp through the slab: R (1 - F)^2 L and the rest.
     The centre row (horizontal rays, they leave the scene) and the centre column (on the slab's
     edge x = 0) are degenerate. tests/test_mitsuba_hard_cases.py traces the same paths in numpy. -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="60"/>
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

    <!-- the lamp: y = 2, x in [-1000, 1000], z in [-1000, 1000], facing down -->
    <shape type="rectangle" id="lamp">
        <transform name="to_world">
            <scale value="1000"/> <rotate x="1" angle="90"/> <translate y="2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="3, 2, 1"/>
        </emitter>
    </shape>

    <!-- the mirror floor: y = -1, facing up -->
    <shape type="rectangle" id="mirror">
        <transform name="to_world">
            <scale value="1000"/> <rotate x="1" angle="-90"/> <translate y="-1"/>
        </transform>
        <bsdf type="conductor">
            <rgb name="eta" value="0.143, 0.374, 1.442"/>
            <rgb name="k" value="3.983, 2.385, 1.603"/>
        </bsdf>
    </shape>

    <!-- the glass slab: x in [0, 1000], y in [1, 1.2], z in [-1000, 1000] -->
    <shape type="cube" id="slab">
        <transform name="to_world">
            <scale x="500" y="0.1" z="1000"/> <translate x="500" y="1.1"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/>
        </bsdf>
    </shape>
</scene>

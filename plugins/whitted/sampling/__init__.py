"""Which camera rays a render casts, and where: our camera rays (`camera_rays`), adaptive
supersampling (`adaptive`), Whitted's corner scheme (`corners`), and colours as a viewer sees
them (`seen`). Mitsuba and Dr.Jit: these drive the whitted integrator on the device."""

"""The commands and reports: the ``whitted`` command line (`cli`), image comparisons (`compare`),
the feature stages (`stages`), what Whitted's model leaves out (`physical`), the accuracy study
(`study`) and progress bars (`progress`)."""

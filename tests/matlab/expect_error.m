% expect_error(f, message): f() raises exactly `message`. Octave puts the MEX function's name
% before its message ("adrcsm_controller: ..."), MATLAB does not: a leading "adrcsm_NAME: "
% is dropped from both before they are compared. Shared by the MEX tests.
function expect_error(f, message)
  strip = @(m) regexprep(m, '^(adrcsm_\w+: )+', '');
  try
    f();
  catch e
    if !strcmp(strip(e.message), strip(message))
      error('expected "%s", got "%s"', strip(message), strip(e.message));
    end
    return;
  end
  error('expected the error "%s"', message);
end

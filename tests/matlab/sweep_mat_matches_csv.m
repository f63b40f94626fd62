function sweep_mat_matches_csv(dir)
  % sweep.mat against sweep.csv of the same `adrcsm sweep --format csv,mat`: every column,
  % under its MATLAB name (characters other than letters, digits and _ become _), numbers
  % bit for bit (nan where the CSV has nan), texts equal, completed as 1 or 0.
  lines = strsplit(strtrim(fileread(fullfile(dir, 'sweep.csv'))), "\n");
  header = strsplit(lines{1}, ',');
  cells = cellfun(@(l) strsplit(l, ',', 'CollapseDelimiters', false), lines(2:end), ...
                  'UniformOutput', false);
  cells = vertcat(cells{:});
  m = load(fullfile(dir, 'sweep.mat'));
  for c = 1:numel(header)
    name = regexprep(header{c}, '[^A-Za-z0-9_]', '_');
    if !isfield(m, name)
      error('sweep.mat: no variable %s (column %s)', name, header{c});
    end
    v = m.(name);
    if numel(v) != rows(cells)
      error('sweep.mat: %s has %d rows, sweep.csv %d', name, numel(v), rows(cells));
    end
    text = cells(:, c);
    if iscell(v)
      same = all(strcmp(v(:), text(:)));
    elseif strcmp(header{c}, 'completed')
      same = all(v(:) == strcmp(text(:), 'true'));
    else
      expected = str2double(text(:));
      same = all(typecast(v(:), 'uint64') == typecast(expected, 'uint64') | ...
                 (isnan(v(:)) & isnan(expected)));
    end
    if !same
      error('sweep.mat: column %s differs from sweep.csv', header{c});
    end
  end
  printf('sweep.mat: %d columns of %d rows equal sweep.csv\n', numel(header), rows(cells));
end
